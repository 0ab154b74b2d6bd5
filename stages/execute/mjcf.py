"""The MJCF of the robot built from the `robot` config (§3): a hand on a horizontal slider,
driven by a force actuator through the servo's lag, holding a rod with a ball at its tip."""

from __future__ import annotations

from stages.robot import RobotSettings

SLIDER, HINGE, ACTUATOR = "slider", "hinge", "hand_force"  # the built model's names


def robot_mjcf(robot: RobotSettings) -> str:
    """MJCF of the robot built from the `robot` config.

    The hinge axis is -y so that positive theta tips the pendulum towards -x, which gives the
    paper's sign in Eq. 1 (+x_ddot cos(theta)/g). theta = qpos of the hinge, 0 upright.
    The hand is driven by a force actuator whose first-order filter is the servo's lag.
    """
    p, hand = robot.pendulum, robot.hand
    lag = robot.servo.lag_s
    # The actuator's force limit: by default twice what the hand's own acceleration limit needs.
    force = robot.servo.force_limit_n or 2.0 * hand.mass_kg * hand.accel_limit_m_s2
    dynamics = f'dyntype="filter" dynprm="{lag}"' if lag > 0 else 'dyntype="none"'
    return f"""<mujoco model="swingup_robot">
  <option timestep="{1.0 / robot.physics_hz!r}" integrator="implicitfast" gravity="0 0 -9.81"
          density="{p.air_density_kg_m3!r}"/>
  <default><geom contype="0" conaffinity="0"/></default>
  <worldbody>
    <body name="hand" pos="0 0 1">
      <joint name="{SLIDER}" type="slide" axis="1 0 0" limited="true"
             range="{-hand.workspace_m} {hand.workspace_m}" solreflimit="0.004 1"/>
      <geom name="hand" type="box" size="0.04 0.04 0.04" mass="{hand.mass_kg}"/>
      <body name="pendulum">
        <joint name="{HINGE}" type="hinge" axis="0 -1 0" damping="{p.damping_nms}"
               frictionloss="{p.frictionloss_nm}"/>
        <geom name="rod" type="cylinder" fromto="0 0 0 0 0 {p.rod_length_m}" size="0.004"
              mass="{p.rod_mass_kg}"/>
        <geom name="tip" type="sphere" pos="0 0 {p.rod_length_m}" size="{p.tip_radius_m}"
              mass="{max(p.tip_mass_kg, 1e-6)}"/>
      </body>
    </body>
  </worldbody>
  <actuator>
    <general name="{ACTUATOR}" joint="{SLIDER}" {dynamics} gainprm="1" biasprm="0 0 0"
             forcelimited="true" forcerange="{-force} {force}"/>
  </actuator>
</mujoco>"""
