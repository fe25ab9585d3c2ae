<mujoco model="cubesat_insertion">
  <!-- The study's world: the input-device LWR at the operator's station (1.5 m away along +y) and
       the remote LWR over the CubeSat backplane. CAM1 is on the remote tool, CAM2 overlooks the
       board. Keyframe "home": both arms in the same joint configuration, the remote plug above the
       board centre. -->
  <include file="../models/common/options.xml"/>
  <include file="../models/lwr/defaults.xml"/>
  <include file="../models/cubesat/defaults.xml"/>
  <include file="../models/lwr/lwr_remote.xml"/>
  <include file="../models/lwr/lwr_input.xml"/>
  <include file="../models/cubesat/backplane.xml"/>
  <worldbody>
    <light name="key" directional="true" pos="0.4 -0.5 2" dir="-0.2 0.25 -1" diffuse="0.45 0.45 0.45"
           specular="0.15 0.15 0.15" castshadow="false"/>
    <light name="fill" directional="true" pos="0 0 2" dir="0.3 0.1 -1" diffuse="0.15 0.15 0.15"
           specular="0 0 0" castshadow="false"/>
    <geom name="table" class="table" type="plane" size="1.5 2.5 0.01" pos="0 0.75 0"/>
    <camera name="cam2" mode="targetbody" target="backplane" pos="0.95 -0.45 0.45" fovy="45"/>
  </worldbody>
  <keyframe>
    <key name="home" qpos="0 0.772032 0 -1.601451 0 0.76811 1.570796  0 0.772032 0 -1.601451 0 0.76811 1.570796"/>
  </keyframe>
</mujoco>
