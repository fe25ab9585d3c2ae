<mujoco model="lwr_scene">
  <!-- One KUKA LWR 4+ with its tool (the plug, CAM1) on a floor, in the study's home
       configuration: the model alone, as MuJoCo Menagerie shows each model in a scene.xml. The
       picture lwr.png is `vfbench render` of camera "overview" (models/README.md). The tool's
       plug uses the CubeSat model's classes, so its defaults are included too. -->
  <include file="../common/options.xml"/>
  <include file="defaults.xml"/>
  <include file="../cubesat/defaults.xml"/>
  <include file="lwr_remote.xml"/>
  <worldbody>
    <light name="key" directional="true" pos="0.4 -0.5 2" dir="-0.2 0.25 -1" diffuse="0.45 0.45 0.45"
           specular="0.15 0.15 0.15" castshadow="false"/>
    <geom name="floor" class="table" type="plane" size="1 1 0.01"/>
    <camera name="overview" mode="targetbody" target="remote_link4" pos="1.3 -1.1 0.9" fovy="45"/>
  </worldbody>
  <keyframe>
    <key name="home" qpos="0 0.772032 0 -1.601451 0 0.76811 1.570796"/>
  </keyframe>
</mujoco>
