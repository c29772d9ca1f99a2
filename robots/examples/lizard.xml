<?xml version="1.0" encoding="utf-8"?>
<!-- lizard: a robot of one's own MJCF, the example of README "Your own robot"
     (robots/examples/lizard-mjcf.toml says which actuators form the genome). Written by
     hand: four two-joint legs, the right ones mirror images of the left ones (axes
     (x, y, z) -> (-x, y, -z)), and a tail that swings sideways. -->
<mujoco model="lizard">
  <compiler angle="radian"/>
  <!-- 1/200 s: 200 steps per 1 s control period. -->
  <option timestep="0.005" gravity="0 0 -9.81" integrator="Euler"/>
  <default>
    <geom contype="1" conaffinity="0" condim="3" friction="0.8 0.005 0.0001" solref="0.02 1" rgba="0.3 0.6 0.3 1"/>
    <joint type="hinge" limited="true" damping="0.3" armature="0.01"/>
    <position kp="30" ctrllimited="true" forcelimited="true" forcerange="-2 2"/>
  </default>
  <asset>
    <texture name="grid" type="2d" builtin="checker" width="512" height="512" rgb1="0.25 0.3 0.35" rgb2="0.35 0.4 0.45" mark="edge" markrgb="0.5 0.55 0.6"/>
    <material name="grid" texture="grid" texuniform="true" texrepeat="2 2" reflectance="0.1"/>
  </asset>
  <worldbody>
    <light directional="true" pos="0 0 3" dir="0 0 -1"/>
    <geom name="floor" type="plane" size="25 25 0.5" material="grid" contype="0" conaffinity="1"/>
    <body name="base" pos="0 0 0.115">
      <freejoint name="root"/>
      <geom name="trunk" type="box" size="0.2 0.07 0.025" mass="1.0"/>
      <body name="fl_thigh" pos="0.15 0.07 0">
        <joint name="fl_hip" axis="0 0 1" range="-0.8 0.8"/>
        <geom name="fl_femur" type="capsule" fromto="0 0 0 0 0.15 0" size="0.012" mass="0.08"/>
        <body name="fl_shin" pos="0 0.15 0">
          <joint name="fl_knee" axis="1 0 0" range="-0.6 0.6"/>
          <geom name="fl_tibia" type="capsule" fromto="0 0 0 0 0.03 -0.1" size="0.012" mass="0.04"/>
        </body>
      </body>
      <body name="fr_thigh" pos="0.15 -0.07 0">
        <joint name="fr_hip" axis="0 0 -1" range="-0.8 0.8"/>
        <geom name="fr_femur" type="capsule" fromto="0 0 0 0 -0.15 0" size="0.012" mass="0.08"/>
        <body name="fr_shin" pos="0 -0.15 0">
          <joint name="fr_knee" axis="-1 0 0" range="-0.6 0.6"/>
          <geom name="fr_tibia" type="capsule" fromto="0 0 0 0 -0.03 -0.1" size="0.012" mass="0.04"/>
        </body>
      </body>
      <body name="hl_thigh" pos="-0.15 0.07 0">
        <joint name="hl_hip" axis="0 0 1" range="-0.8 0.8"/>
        <geom name="hl_femur" type="capsule" fromto="0 0 0 0 0.15 0" size="0.012" mass="0.08"/>
        <body name="hl_shin" pos="0 0.15 0">
          <joint name="hl_knee" axis="1 0 0" range="-0.6 0.6"/>
          <geom name="hl_tibia" type="capsule" fromto="0 0 0 0 0.03 -0.1" size="0.012" mass="0.04"/>
        </body>
      </body>
      <body name="hr_thigh" pos="-0.15 -0.07 0">
        <joint name="hr_hip" axis="0 0 -1" range="-0.8 0.8"/>
        <geom name="hr_femur" type="capsule" fromto="0 0 0 0 -0.15 0" size="0.012" mass="0.08"/>
        <body name="hr_shin" pos="0 -0.15 0">
          <joint name="hr_knee" axis="-1 0 0" range="-0.6 0.6"/>
          <geom name="hr_tibia" type="capsule" fromto="0 0 0 0 -0.03 -0.1" size="0.012" mass="0.04"/>
        </body>
      </body>
      <body name="tail" pos="-0.2 0 0">
        <joint name="tail" axis="0 0 1" range="-0.7 0.7"/>
        <geom name="tail" type="capsule" fromto="0 0 0 -0.15 0 0" size="0.015" mass="0.1"/>
      </body>
    </body>
  </worldbody>
  <actuator>
    <position name="fl_hip" joint="fl_hip" ctrlrange="-0.8 0.8"/>
    <position name="fl_knee" joint="fl_knee" ctrlrange="-0.6 0.6"/>
    <position name="fr_hip" joint="fr_hip" ctrlrange="-0.8 0.8"/>
    <position name="fr_knee" joint="fr_knee" ctrlrange="-0.6 0.6"/>
    <position name="hl_hip" joint="hl_hip" ctrlrange="-0.8 0.8"/>
    <position name="hl_knee" joint="hl_knee" ctrlrange="-0.6 0.6"/>
    <position name="hr_hip" joint="hr_hip" ctrlrange="-0.8 0.8"/>
    <position name="hr_knee" joint="hr_knee" ctrlrange="-0.6 0.6"/>
    <position name="tail" joint="tail" ctrlrange="-0.7 0.7"/>
  </actuator>
</mujoco>
