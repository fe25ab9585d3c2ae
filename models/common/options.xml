<mujoco>
  <!-- Simulation and visual options shared by every vfbench scene (see models/README.md). -->
  <compiler angle="degree" autolimits="true"/>
  <!-- Stiff plug-in-socket contact needs Newton and no-slip iterations (DESIGN.md contact probe). -->
  <option timestep="0.001" integrator="Euler" solver="Newton" iterations="50" tolerance="1e-10"
          noslip_iterations="3" cone="pyramidal" gravity="0 0 -9.81"/>
  <size njmax="500" nconmax="100"/>
  <visual>
    <!-- Offscreen buffer for CAM1 at 640x480. No multisampling, no shadows: 142 fps (DESIGN.md). -->
    <global offwidth="640" offheight="480"/>
    <quality shadowsize="0" offsamples="0" numslices="12" numstacks="6" numquads="1"/>
    <map znear="0.005" zfar="20"/>
    <headlight ambient="0.15 0.15 0.15" diffuse="0.25 0.25 0.25" specular="0.02 0.02 0.02"/>
  </visual>
</mujoco>
