<!-- A cart-pole written in another project's style (not for this suite): RK4 at a 10 ms
     timestep, a geared motor on the cart, and one sensor, on the pole's hinge only. -->
<mujoco model="foreign cart-pole">
  <compiler inertiafromgeom="true"/>
  <option gravity="0 0 -9.81" integrator="RK4" timestep="0.01"/>
  <default>
    <joint damping="0.5"/>
    <geom contype="0" conaffinity="0"/>
  </default>
  <worldbody>
    <body name="cart">
      <joint name="slider" type="slide" axis="1 0 0" limited="true" range="-2 2"/>
      <geom name="cart" type="box" size="0.1 0.05 0.05" mass="1"/>
      <body name="pole">
        <joint name="hinge" type="hinge" axis="0 1 0" limited="true" range="-90 90"/>
        <geom name="pole" type="capsule" fromto="0 0 0 0 0 0.5" size="0.02" mass="0.1"/>
      </body>
    </body>
  </worldbody>
  <actuator>
    <motor name="push" joint="slider" gear="10" ctrllimited="true" ctrlrange="-5 5"/>
  </actuator>
  <sensor>
    <jointpos name="pole_angle" joint="hinge"/>
  </sensor>
</mujoco>
