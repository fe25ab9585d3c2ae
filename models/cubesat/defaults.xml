<mujoco>
  <!-- Default classes of the CubeSat backplane, sockets, plug and table; sources in
       models/cubesat/README.md. Collision bits: 0 environment, 1 plug, 2 arm. -->
  <default>
    <!-- Stiff contacts for the plug in its socket (DESIGN.md contact probe): timeconst 2 dt,
         no margin, friction at most 0.5 on the 45-degree chamfers. -->
    <default class="stiff_contact">
      <geom solref="0.002 1" solimp="0.99 0.999 0.0001 0.5 2" margin="0" condim="3" friction="0.5 0.005 0.0001"/>
      <default class="plug">
        <geom contype="2" conaffinity="1" rgba="0.88 0.88 0.86 1" mass="0.01"/>
      </default>
      <default class="subsystem_board">
        <geom contype="4" conaffinity="1" rgba="0.1 0.45 0.2 1" mass="0.05"/>
      </default>
      <default class="backplane">
        <geom contype="1" conaffinity="6"/>
        <site group="5" size="0.002" rgba="0 1 0 1"/>
        <default class="mount">
          <geom rgba="0.35 0.35 0.38 1"/>
        </default>
        <default class="board">
          <geom rgba="0.05 0.2 0.11 1"/>
        </default>
        <default class="housing">
          <geom rgba="0.86 0.84 0.78 1"/>
        </default>
        <default class="housing_damaged">
          <!-- Socket E: scorched, visibly darker and red-brown. -->
          <geom rgba="0.55 0.3 0.24 1"/>
        </default>
        <default class="cavity_floor">
          <geom rgba="0.12 0.12 0.12 1"/>
        </default>
        <default class="socket_site">
          <site group="5"/>
        </default>
      </default>
      <default class="table">
        <geom contype="1" conaffinity="6" rgba="0.16 0.16 0.17 1"/>
      </default>
    </default>
  </default>
</mujoco>
