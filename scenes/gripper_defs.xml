<!--
  Top-level parts of gripper.xml: defaults, the joint coupling and the actuator. Include at the
  top level of every scene that mounts gripper.xml.

  Actuator "gripper": ctrl = target angle of the proximal joints (rad), -0.4 open ... 0.9
  closed. It drives gripper_a_1; equality constraints make every other finger joint follow
  (proximal q, medial and distal -q/2). With ctrl 0.9 and a 4-8 cm object in between, the
  servo squeezes with kp * (0.9 - q) = 5-6 N m on the coupled fingers: enough to lift and hold
  4-7 cm objects of up to 0.25 kg without slip (tests/test_scenes.cpp, GraspPick; a stronger
  grip does not change the result).
-->
<mujoco>
  <default>
    <default class="gripper">
      <!-- Same collision filter as the arm: touch the world, not each other. -->
      <geom contype="2" conaffinity="1" condim="3" friction="0.9 0.005 0.0001"
            material="tool_grey" group="0"/>
      <joint type="hinge" limited="true" axis="0 -1 0" damping="0.05" armature="0.002"/>
      <site group="3"/>
      <default class="gripper_prox"><joint range="-0.4 0.9"/></default>
      <default class="gripper_tip"><joint range="-0.45 0.2"/></default>
      <default class="gripper_dark"><geom material="tool_black"/></default>
      <default class="gripper_metal"><geom material="tool_metal"/></default>
      <!-- Rubber pads: high friction, torsional friction (condim 4) so a held box does not spin. -->
      <default class="gripper_pad">
        <geom material="tool_black" condim="4" friction="1.2 0.01 0.0001" solref="0.004 1"/>
      </default>
    </default>
  </default>

  <equality>
    <joint name="gripper_b_1" joint1="gripper_b_1" joint2="gripper_a_1" polycoef="0 1 0 0 0" solref="0.004 1"/>
    <joint name="gripper_c_1" joint1="gripper_c_1" joint2="gripper_a_1" polycoef="0 1 0 0 0" solref="0.004 1"/>
    <joint name="gripper_a_2" joint1="gripper_a_2" joint2="gripper_a_1" polycoef="0 -0.5 0 0 0" solref="0.004 1"/>
    <joint name="gripper_a_3" joint1="gripper_a_3" joint2="gripper_a_1" polycoef="0 -0.5 0 0 0" solref="0.004 1"/>
    <joint name="gripper_b_2" joint1="gripper_b_2" joint2="gripper_a_1" polycoef="0 -0.5 0 0 0" solref="0.004 1"/>
    <joint name="gripper_b_3" joint1="gripper_b_3" joint2="gripper_a_1" polycoef="0 -0.5 0 0 0" solref="0.004 1"/>
    <joint name="gripper_c_2" joint1="gripper_c_2" joint2="gripper_a_1" polycoef="0 -0.5 0 0 0" solref="0.004 1"/>
    <joint name="gripper_c_3" joint1="gripper_c_3" joint2="gripper_a_1" polycoef="0 -0.5 0 0 0" solref="0.004 1"/>
  </equality>

  <actuator>
    <position name="gripper" joint="gripper_a_1" kp="8" ctrlrange="-0.4 0.9" forcerange="-8 8"/>
  </actuator>
</mujoco>
