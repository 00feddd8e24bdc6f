<!--
  An HRP-2-like biped for stride (issue 16): a model OF THE KIND, not HRP-2 itself. Its numbers
  are of the order of those published for HRP-2 (Kaneko et al., "Humanoid robot HRP-2", ICRA
  2004: 1.54 m, 58 kg, legs of 0.30 m + 0.30 m) and of the thesis (Herdt, "Model predictive
  control of a humanoid robot"): the sole of herdt2010 (0.2172 x 0.138 m), legs about 30 % of the
  total mass (§3.6.2), a toe joint on each foot (§3.3). Every number below that is not one of
  those is an assumption, marked as such, chosen to be plausible for a robot of this size.

  Kinematics (both legs, mirrored in y): the hip's yaw (z), roll (x) and pitch (y) axes meet at
  the hip point, 0.06 m to the side of the waist (assumption, HRP-2's published hip spacing is of
  this order); the thigh (0.30 m) and shank (0.30 m) hang straight down along -z at q = 0; the
  ankle's pitch (y) and roll (x) axes meet at the ankle point, 0.105 m above the sole (assumption).
  This is the structure the analytic leg IK of robot/biped.cpp needs; the loader checks it.
  The sole (heel part + toe) is centred under the ankle; the toe joint (pitch, about -y) lies 0.07 m
  behind the sole's front edge (assumption), so the toe segment is 0.07 m of the 0.2172 m.

  Masses (total 58 kg): trunk 40.6 kg (waist, chest, head and arms as one rigid body, a box
  0.25 x 0.35 x 0.60 m on the hip line whose CoM lies 0.356 m above it, higher than its middle
  because head and arms sit on top: chosen so that in HRP-2's half-sitting posture, hip pitch
  -26 deg, knee 50 deg, ankle pitch -24 deg, waist 0.6487 m above the ground, the whole robot's
  CoM is at 0.814 m, herdt2010's CoM height, i.e. 0.165 m above the hips); each leg 8.7 kg (30 %
  of the total for both legs): hip yaw and roll links
  0.4 kg each (actuator housings, assumption), thigh 4.0 kg, shank 2.4 kg, ankle pitch link
  0.3 kg, foot 0.9 kg, toe 0.3 kg.
  Inertias: solid boxes of the stated mass and the link's size, I = m (b² + c²) / 12 per axis
  (assumption: uniform density).

  Joint limits [deg] (assumption, of the order of HRP-2's): hip yaw -45..30 (left: + turns the
  toes outwards), hip roll -20..35 (left: + abducts), hip pitch -125..42 (- flexes forward),
  knee 0..150 (+ flexes), ankle pitch -75..42, ankle roll -20..35 (left), toe 0..60 (+ lifts the
  heel part about the toe: the toe turns about -y relative to the foot, so that with the foot
  turned heel up by an angle the toe segment lies flat when the toe joint has that angle). The right leg's yaw, roll and ankle-roll ranges are mirrored.
-->
<mujoco model="hrp2_like">
  <compiler angle="degree" autolimits="true"/>
  <option gravity="0 0 -9.81" timestep="0.005"/>
  <default>
    <joint limited="true" damping="0.1" armature="0.01"/>
    <geom contype="0" conaffinity="0" rgba="0.7 0.7 0.75 1"/>
  </default>
  <worldbody>
    <geom name="floor" type="plane" size="5 5 0.1" rgba="0.9 0.9 0.9 1"/>
    <body name="waist" pos="0 0 0.705">
      <freejoint name="root"/>
      <!-- 40.6 kg, CoM 0.356 m above the hips; inertia of a uniform box 0.25 x 0.35 x 0.60 m: Ixx = m(0.35² + 0.60²)/12 = 1.6325, Iyy = m(0.25² + 0.60²)/12 = 1.4294, Izz = m(0.25² + 0.35²)/12 = 0.6259 -->
      <inertial pos="0 0 0.356" mass="40.6" diaginertia="1.6325 1.4294 0.6259"/>
      <geom name="trunk" type="box" pos="0 0 0.30" size="0.125 0.175 0.30"/>
      <site name="waist" pos="0 0 0" size="0.01"/>

      <body name="left_hip_yaw_link" pos="0 0.06 0">
        <joint name="left_hip_yaw" axis="0 0 1" range="-45 30"/>
        <inertial pos="0 0 0" mass="0.4" diaginertia="0.0005 0.0005 0.0005"/>
        <body name="left_hip_roll_link" pos="0 0 0">
          <joint name="left_hip_roll" axis="1 0 0" range="-20 35"/>
          <inertial pos="0 0 0" mass="0.4" diaginertia="0.0005 0.0005 0.0005"/>
          <body name="left_thigh" pos="0 0 0">
            <joint name="left_hip_pitch" axis="0 1 0" range="-125 42"/>
            <!-- 4.0 kg; box 0.12 x 0.12 x 0.30: Ixx = Iyy = m(0.12² + 0.30²)/12 = 0.0348, Izz = m(2 · 0.12²)/12 = 0.0096 -->
            <inertial pos="0 0 -0.15" mass="4.0" diaginertia="0.0348 0.0348 0.0096"/>
            <geom type="box" pos="0 0 -0.15" size="0.06 0.06 0.15"/>
            <body name="left_shank" pos="0 0 -0.30">
              <joint name="left_knee" axis="0 1 0" range="0 150"/>
              <!-- 2.4 kg; box 0.10 x 0.10 x 0.30: Ixx = Iyy = m(0.10² + 0.30²)/12 = 0.0200, Izz = m(2 · 0.10²)/12 = 0.0040 -->
              <inertial pos="0 0 -0.15" mass="2.4" diaginertia="0.0200 0.0200 0.0040"/>
              <geom type="box" pos="0 0 -0.15" size="0.05 0.05 0.15"/>
              <body name="left_ankle_pitch_link" pos="0 0 -0.30">
                <joint name="left_ankle_pitch" axis="0 1 0" range="-75 42"/>
                <inertial pos="0 0 0" mass="0.3" diaginertia="0.0003 0.0003 0.0003"/>
                <body name="left_foot" pos="0 0 0">
                  <joint name="left_ankle_roll" axis="1 0 0" range="-20 35"/>
                  <!-- 0.9 kg; heel part 0.1472 x 0.138 x 0.02 below the ankle at sole height -->
                  <inertial pos="-0.035 0 -0.09" mass="0.9" diaginertia="0.0015 0.0017 0.0030"/>
                  <geom name="left_heel" type="box" pos="-0.035 0 -0.095" size="0.0736 0.069 0.01"/>
                  <site name="left_ankle" pos="0 0 0" size="0.01"/>
                  <site name="left_sole" pos="0 0 -0.105" size="0.01"/>
                  <body name="left_toe" pos="0.0386 0 -0.105">
                    <joint name="left_toe" axis="0 -1 0" range="0 60"/>
                    <!-- 0.3 kg; 0.07 x 0.138 x 0.02 -->
                    <inertial pos="0.035 0 0.01" mass="0.3" diaginertia="0.0005 0.0001 0.0006"/>
                    <geom name="left_toe" type="box" pos="0.035 0 0.01" size="0.035 0.069 0.01"/>
                    <site name="left_toe_tip" pos="0.07 0 0" size="0.01"/>
                  </body>
                </body>
              </body>
            </body>
          </body>
        </body>
      </body>

      <body name="right_hip_yaw_link" pos="0 -0.06 0">
        <joint name="right_hip_yaw" axis="0 0 1" range="-30 45"/>
        <inertial pos="0 0 0" mass="0.4" diaginertia="0.0005 0.0005 0.0005"/>
        <body name="right_hip_roll_link" pos="0 0 0">
          <joint name="right_hip_roll" axis="1 0 0" range="-35 20"/>
          <inertial pos="0 0 0" mass="0.4" diaginertia="0.0005 0.0005 0.0005"/>
          <body name="right_thigh" pos="0 0 0">
            <joint name="right_hip_pitch" axis="0 1 0" range="-125 42"/>
            <inertial pos="0 0 -0.15" mass="4.0" diaginertia="0.0348 0.0348 0.0096"/>
            <geom type="box" pos="0 0 -0.15" size="0.06 0.06 0.15"/>
            <body name="right_shank" pos="0 0 -0.30">
              <joint name="right_knee" axis="0 1 0" range="0 150"/>
              <inertial pos="0 0 -0.15" mass="2.4" diaginertia="0.0200 0.0200 0.0040"/>
              <geom type="box" pos="0 0 -0.15" size="0.05 0.05 0.15"/>
              <body name="right_ankle_pitch_link" pos="0 0 -0.30">
                <joint name="right_ankle_pitch" axis="0 1 0" range="-75 42"/>
                <inertial pos="0 0 0" mass="0.3" diaginertia="0.0003 0.0003 0.0003"/>
                <body name="right_foot" pos="0 0 0">
                  <joint name="right_ankle_roll" axis="1 0 0" range="-35 20"/>
                  <inertial pos="-0.035 0 -0.09" mass="0.9" diaginertia="0.0015 0.0017 0.0030"/>
                  <geom name="right_heel" type="box" pos="-0.035 0 -0.095" size="0.0736 0.069 0.01"/>
                  <site name="right_ankle" pos="0 0 0" size="0.01"/>
                  <site name="right_sole" pos="0 0 -0.105" size="0.01"/>
                  <body name="right_toe" pos="0.0386 0 -0.105">
                    <joint name="right_toe" axis="0 -1 0" range="0 60"/>
                    <inertial pos="0.035 0 0.01" mass="0.3" diaginertia="0.0005 0.0001 0.0006"/>
                    <geom name="right_toe" type="box" pos="0.035 0 0.01" size="0.035 0.069 0.01"/>
                    <site name="right_toe_tip" pos="0.07 0 0" size="0.01"/>
                  </body>
                </body>
              </body>
            </body>
          </body>
        </body>
      </body>
    </body>
  </worldbody>
</mujoco>
