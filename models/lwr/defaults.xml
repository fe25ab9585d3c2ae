<mujoco>
  <!-- Default classes of the KUKA LWR 4+ model; sources of every number in models/lwr/README.md. -->
  <default>
    <default class="lwr">
      <joint type="hinge" limited="true"/>
      <motor gear="1" ctrllimited="true"/>
      <!-- Collision bit 2 (arm): collides with the environment (bit 0) only; no self-collision. -->
      <geom contype="4" conaffinity="1" condim="3" friction="0.8 0.005 0.0001"/>
      <site group="5" size="0.004" rgba="1 0 0 1"/>
      <default class="lwr_proximal">
        <joint damping="0.5" armature="0.1"/>
      </default>
      <default class="lwr_distal">
        <joint damping="0.2" armature="0.05"/>
      </default>
      <default class="lwr_link">
        <geom rgba="0.95 0.45 0.08 1"/>
      </default>
      <default class="lwr_marker">
        <site group="5"/>
      </default>
      <default class="tool_body">
        <geom rgba="0.25 0.25 0.27 1"/>
      </default>
    </default>
  </default>
</mujoco>
