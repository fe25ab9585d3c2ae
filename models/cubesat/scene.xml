<mujoco model="cubesat_scene">
  <!-- The CubeSat backplane with its six sockets A–F on the table: the model alone, as MuJoCo
       Menagerie shows each model in a scene.xml. The picture cubesat.png is `vfbench render` of
       camera "overview" (models/README.md). -->
  <include file="../common/options.xml"/>
  <include file="defaults.xml"/>
  <include file="backplane.xml"/>
  <worldbody>
    <light name="key" directional="true" pos="0.4 -0.5 2" dir="-0.2 0.25 -1" diffuse="0.45 0.45 0.45"
           specular="0.15 0.15 0.15" castshadow="false"/>
    <light name="fill" directional="true" pos="0 0 2" dir="0.3 0.1 -1" diffuse="0.15 0.15 0.15"
           specular="0 0 0" castshadow="false"/>
    <geom name="table" class="table" type="plane" size="1 1 0.01"/>
    <camera name="overview" mode="targetbody" target="backplane" pos="0.72 -0.17 0.24" fovy="30"/>
  </worldbody>
  <keyframe>
    <key name="home"/>
  </keyframe>
</mujoco>
