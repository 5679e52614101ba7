<!-- Floor, light and materials shared by the scenes (included after porthos.xml). -->
<mujoco>
  <asset>
    <texture name="floor_grid" type="2d" builtin="checker" rgb1="0.82 0.82 0.80" rgb2="0.70 0.70 0.68"
             width="256" height="256"/>
    <material name="floor" texture="floor_grid" texrepeat="8 8" texuniform="true" reflectance="0"/>
    <material name="wall" rgba="0.62 0.64 0.68 1"/>
    <material name="wood" rgba="0.55 0.40 0.25 1"/>
  </asset>
  <visual>
    <headlight ambient="0.35 0.35 0.35" diffuse="0.5 0.5 0.5" specular="0.1 0.1 0.1"/>
  </visual>
  <worldbody>
    <light name="sun" directional="true" castshadow="false" pos="0 0 10" dir="-0.3 0.2 -1"
           diffuse="0.6 0.6 0.6"/>
    <geom name="floor" type="plane" size="0 0 0.05" material="floor" group="0" friction="0.5 0.005 0.0001"/>
  </worldbody>
</mujoco>
