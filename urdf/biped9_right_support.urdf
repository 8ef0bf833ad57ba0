<?xml version='1.0' encoding='utf-8'?>
<robot name="biped9_right_support">
  <link name="right_toe">
    <inertial>
      <origin xyz="0.0828 0.0 0.0" rpy="0.0 0.0 0.0"/>
      <mass value="0.6"/>
      <inertia ixx="0.00016666666666666666" ixy="0.0" ixz="0.0" iyy="0.00016666666666666666" iyz="0.0" izz="0.00016666666666666666"/>
    </inertial>
    <visual>
      <geometry>
        <box size="0.02 0.02 0.1077"/>
      </geometry>
      <origin xyz="0.05385 -0.11 0.0" rpy="-0.0 1.5707963267948966 0.0"/>
      <material name="right">
        <color rgba="0.0 0.45 0.74 1.0"/>
      </material>
    </visual>
  </link>
  <link name="right_M"/>
  <link name="right_B"/>
  <link name="right_heel">
    <inertial>
      <origin xyz="-0.052506925594709444 0.0 0.01946850699441656" rpy="0.0 0.0 0.0"/>
      <mass value="0.6"/>
      <inertia ixx="0.00016666666666666666" ixy="0.0" ixz="0.0" iyy="0.00016666666666666666" iyz="0.0" izz="0.00016666666666666666"/>
    </inertial>
    <visual>
      <geometry>
        <box size="0.02 0.02 0.07664120513646254"/>
      </geometry>
      <origin xyz="-0.06536291211997924 -0.11 0.019140426515071304" rpy="3.141592653589793 -1.0477963267948966 3.141592653589793"/>
      <material name="right">
        <color rgba="0.0 0.45 0.74 1.0"/>
      </material>
    </visual>
    <visual>
      <geometry>
        <box size="0.02 0.02 0.09856099420333894"/>
      </geometry>
      <origin xyz="-0.04928049710166947 -0.11 0.0" rpy="-0.0 1.5707963267948966 0.0"/>
      <material name="right">
        <color rgba="0.0 0.45 0.74 1.0"/>
      </material>
    </visual>
    <visual>
      <geometry>
        <box size="0.02 0.02 0.05"/>
      </geometry>
      <origin xyz="-0.016082415018309766 -0.11 0.019140426515071304" rpy="0.0 -0.6987963267948966 0.0"/>
      <material name="right">
        <color rgba="0.0 0.45 0.74 1.0"/>
      </material>
    </visual>
  </link>
  <link name="right_K"/>
  <link name="right_A"/>
  <link name="right_shin">
    <inertial>
      <origin xyz="0.0 0.0 0.267" rpy="0.0 0.0 0.0"/>
      <mass value="4.55"/>
      <inertia ixx="0.105" ixy="0.0" ixz="0.0" iyy="0.105" iyz="0.0" izz="0.105"/>
    </inertial>
    <visual>
      <geometry>
        <box size="0.07 0.07 0.502"/>
      </geometry>
      <origin xyz="0.0 -0.11 0.251" rpy="0.0 0.0 0.0"/>
      <material name="right">
        <color rgba="0.0 0.45 0.74 1.0"/>
      </material>
    </visual>
  </link>
  <link name="right_thigh">
    <inertial>
      <origin xyz="0.0 0.0 0.247" rpy="0.0 0.0 0.0"/>
      <mass value="7.63"/>
      <inertia ixx="0.089" ixy="0.0" ixz="0.0" iyy="0.089" iyz="0.0" izz="0.089"/>
    </inertial>
    <visual>
      <geometry>
        <box size="0.07 0.07 0.431"/>
      </geometry>
      <origin xyz="0.0 -0.11 0.2155" rpy="0.0 0.0 0.0"/>
      <material name="right">
        <color rgba="0.0 0.45 0.74 1.0"/>
      </material>
    </visual>
  </link>
  <link name="trunk">
    <inertial>
      <origin xyz="0.0 0.0 0.28" rpy="0.0 0.0 0.0"/>
      <mass value="49.0"/>
      <inertia ixx="2.35" ixy="0.0" ixz="0.0" iyy="2.35" iyz="0.0" izz="2.35"/>
    </inertial>
    <visual>
      <geometry>
        <box size="0.07 0.07 0.827"/>
      </geometry>
      <origin xyz="0.0 0.0 0.4135" rpy="0.0 0.0 0.0"/>
      <material name="trunk">
        <color rgba="0.5 0.5 0.5 1.0"/>
      </material>
    </visual>
  </link>
  <link name="trunk_hip"/>
  <link name="trunk_top"/>
  <link name="left_thigh">
    <inertial>
      <origin xyz="0.0 0.0 -0.184" rpy="0.0 0.0 0.0"/>
      <mass value="7.63"/>
      <inertia ixx="0.089" ixy="0.0" ixz="0.0" iyy="0.089" iyz="0.0" izz="0.089"/>
    </inertial>
    <visual>
      <geometry>
        <box size="0.07 0.07 0.431"/>
      </geometry>
      <origin xyz="0.0 0.11 -0.2155" rpy="3.141592653589793 -1.2246467991473532e-16 3.141592653589793"/>
      <material name="left">
        <color rgba="0.85 0.33 0.1 1.0"/>
      </material>
    </visual>
  </link>
  <link name="left_shin">
    <inertial>
      <origin xyz="0.0 0.0 -0.235" rpy="0.0 0.0 0.0"/>
      <mass value="4.55"/>
      <inertia ixx="0.105" ixy="0.0" ixz="0.0" iyy="0.105" iyz="0.0" izz="0.105"/>
    </inertial>
    <visual>
      <geometry>
        <box size="0.07 0.07 0.502"/>
      </geometry>
      <origin xyz="0.0 0.11 -0.251" rpy="3.141592653589793 -1.2246467991473532e-16 3.141592653589793"/>
      <material name="left">
        <color rgba="0.85 0.33 0.1 1.0"/>
      </material>
    </visual>
  </link>
  <link name="left_heel">
    <inertial>
      <origin xyz="-0.020342095558089912 0.0 -0.018812346035726048" rpy="0.0 0.0 0.0"/>
      <mass value="0.6"/>
      <inertia ixx="0.00016666666666666666" ixy="0.0" ixz="0.0" iyy="0.00016666666666666666" iyz="0.0" izz="0.00016666666666666666"/>
    </inertial>
    <visual>
      <geometry>
        <box size="0.02 0.02 0.07664120513646254"/>
      </geometry>
      <origin xyz="-0.033198082083359705 0.11 -0.019140426515071304" rpy="3.141592653589793 -1.0477963267948966 3.141592653589793"/>
      <material name="left">
        <color rgba="0.85 0.33 0.1 1.0"/>
      </material>
    </visual>
    <visual>
      <geometry>
        <box size="0.02 0.02 0.09856099420333894"/>
      </geometry>
      <origin xyz="-0.01711566706504994 0.11 -0.03828085303014261" rpy="-0.0 1.5707963267948966 0.0"/>
      <material name="left">
        <color rgba="0.85 0.33 0.1 1.0"/>
      </material>
    </visual>
    <visual>
      <geometry>
        <box size="0.02 0.02 0.05"/>
      </geometry>
      <origin xyz="0.016082415018309766 0.11 -0.019140426515071304" rpy="0.0 -0.6987963267948966 0.0"/>
      <material name="left">
        <color rgba="0.85 0.33 0.1 1.0"/>
      </material>
    </visual>
  </link>
  <link name="left_K"/>
  <link name="left_A"/>
  <link name="left_toe">
    <inertial>
      <origin xyz="0.0828 0.0 0.0" rpy="0.0 0.0 0.0"/>
      <mass value="0.6"/>
      <inertia ixx="0.00016666666666666666" ixy="0.0" ixz="0.0" iyy="0.00016666666666666666" iyz="0.0" izz="0.00016666666666666666"/>
    </inertial>
    <visual>
      <geometry>
        <box size="0.02 0.02 0.1077"/>
      </geometry>
      <origin xyz="0.05385 0.11 0.0" rpy="-0.0 1.5707963267948966 0.0"/>
      <material name="left">
        <color rgba="0.85 0.33 0.1 1.0"/>
      </material>
    </visual>
  </link>
  <link name="left_M"/>
  <link name="left_B"/>
  <joint name="right_M_fixed" type="fixed">
    <parent link="right_toe"/>
    <child link="right_M"/>
    <origin xyz="0.0 0.0 0.0" rpy="0.0 0.0 0.0"/>
  </joint>
  <joint name="right_B_fixed" type="fixed">
    <parent link="right_toe"/>
    <child link="right_B"/>
    <origin xyz="0.1077 0.0 0.0" rpy="0.0 0.0 0.0"/>
  </joint>
  <joint name="right_mtp" type="revolute">
    <parent link="right_toe"/>
    <child link="right_heel"/>
    <origin xyz="0.0 0.0 0.0" rpy="0.0 0.0 0.0"/>
    <axis xyz="0.0 1.0 0.0"/>
    <limit effort="5000.0" velocity="100.0" lower="-3.141592653589793" upper="3.141592653589793"/>
  </joint>
  <joint name="right_K_fixed" type="fixed">
    <parent link="right_heel"/>
    <child link="right_K"/>
    <origin xyz="-0.03216483003661953 0.0 0.03828085303014261" rpy="0.0 0.0 0.0"/>
  </joint>
  <joint name="right_A_fixed" type="fixed">
    <parent link="right_heel"/>
    <child link="right_A"/>
    <origin xyz="-0.09856099420333894 0.0 0.0" rpy="0.0 0.0 0.0"/>
  </joint>
  <joint name="right_ankle" type="revolute">
    <parent link="right_heel"/>
    <child link="right_shin"/>
    <origin xyz="-0.03216483003661953 0.0 0.03828085303014261" rpy="0.0 0.0 0.0"/>
    <axis xyz="0.0 1.0 0.0"/>
    <limit effort="5000.0" velocity="100.0" lower="-3.141592653589793" upper="3.141592653589793"/>
  </joint>
  <joint name="right_knee" type="revolute">
    <parent link="right_shin"/>
    <child link="right_thigh"/>
    <origin xyz="0.0 0.0 0.502" rpy="0.0 0.0 0.0"/>
    <axis xyz="0.0 1.0 0.0"/>
    <limit effort="5000.0" velocity="100.0" lower="-3.141592653589793" upper="3.141592653589793"/>
  </joint>
  <joint name="right_hip" type="revolute">
    <parent link="right_thigh"/>
    <child link="trunk"/>
    <origin xyz="0.0 0.0 0.431" rpy="0.0 0.0 0.0"/>
    <axis xyz="0.0 1.0 0.0"/>
    <limit effort="5000.0" velocity="100.0" lower="-3.141592653589793" upper="3.141592653589793"/>
  </joint>
  <joint name="trunk_hip_fixed" type="fixed">
    <parent link="trunk"/>
    <child link="trunk_hip"/>
    <origin xyz="0.0 0.0 0.0" rpy="0.0 0.0 0.0"/>
  </joint>
  <joint name="trunk_top_fixed" type="fixed">
    <parent link="trunk"/>
    <child link="trunk_top"/>
    <origin xyz="0.0 0.0 0.827" rpy="0.0 0.0 0.0"/>
  </joint>
  <joint name="left_hip" type="revolute">
    <parent link="trunk"/>
    <child link="left_thigh"/>
    <origin xyz="0.0 0.0 0.0" rpy="0.0 0.0 0.0"/>
    <axis xyz="0.0 1.0 0.0"/>
    <limit effort="5000.0" velocity="100.0" lower="-3.141592653589793" upper="3.141592653589793"/>
  </joint>
  <joint name="left_knee" type="revolute">
    <parent link="left_thigh"/>
    <child link="left_shin"/>
    <origin xyz="-0.0 0.0 -0.431" rpy="0.0 0.0 0.0"/>
    <axis xyz="0.0 1.0 0.0"/>
    <limit effort="5000.0" velocity="100.0" lower="-3.141592653589793" upper="3.141592653589793"/>
  </joint>
  <joint name="left_ankle" type="revolute">
    <parent link="left_shin"/>
    <child link="left_heel"/>
    <origin xyz="-0.0 0.0 -0.502" rpy="0.0 0.0 0.0"/>
    <axis xyz="0.0 1.0 0.0"/>
    <limit effort="5000.0" velocity="100.0" lower="-3.141592653589793" upper="3.141592653589793"/>
  </joint>
  <joint name="left_K_fixed" type="fixed">
    <parent link="left_heel"/>
    <child link="left_K"/>
    <origin xyz="0.0 0.0 0.0" rpy="0.0 0.0 0.0"/>
  </joint>
  <joint name="left_A_fixed" type="fixed">
    <parent link="left_heel"/>
    <child link="left_A"/>
    <origin xyz="-0.06639616416671941 0.0 -0.03828085303014261" rpy="0.0 0.0 0.0"/>
  </joint>
  <joint name="left_mtp" type="revolute">
    <parent link="left_heel"/>
    <child link="left_toe"/>
    <origin xyz="0.03216483003661953 0.0 -0.03828085303014261" rpy="0.0 0.0 0.0"/>
    <axis xyz="0.0 1.0 0.0"/>
    <limit effort="5000.0" velocity="100.0" lower="-3.141592653589793" upper="3.141592653589793"/>
  </joint>
  <joint name="left_M_fixed" type="fixed">
    <parent link="left_toe"/>
    <child link="left_M"/>
    <origin xyz="0.0 0.0 0.0" rpy="0.0 0.0 0.0"/>
  </joint>
  <joint name="left_B_fixed" type="fixed">
    <parent link="left_toe"/>
    <child link="left_B"/>
    <origin xyz="0.1077 0.0 0.0" rpy="0.0 0.0 0.0"/>
  </joint>
  <material name="left">
    <color rgba="0.85 0.33 0.1 1.0"/>
  </material>
  <material name="right">
    <color rgba="0.0 0.45 0.74 1.0"/>
  </material>
  <material name="trunk">
    <color rgba="0.5 0.5 0.5 1.0"/>
  </material>
</robot>
