# The URIS architecture of thesis Fig. 6.18 on its three computers.
#
#   o2ca2 launch deployments/uris.yaml                   # the three hosts simulated on this machine
#   o2ca2 deploy certs deployments/uris.yaml             # once, then copy deployments/certs/ to each host
#   o2ca2 launch deployments/uris.yaml --host onboard    # on the onboard computer (same for the others)
#   o2ca2 doctor deployments/uris.yaml [--host NAME]     # what is up, what to fix
#
# Periods and priorities come from each interface's IDL (@period, @priority); an object's `period`
# or `priority` here overrides them. The simulator stands where the hardware stood: its device
# objects (motor drivers, cameras, water sensors) share one process with it (group `simulator`).
# See docs/deployment.md for every field.

system:
  name: uris
  time_scale: 1.0             # simulated seconds per wall second
  name_servers: [onboard, supervision]   # the second one is a replica
  lease_s: 2.0                # a lost host's objects leave the name server after ≈ lease + 1.5 s
  startup_timeout_s: 90.0     # per start step; the first imports (numpy, torch) are slow
  stop_timeout_s: 5.0
  restart: {policy: on-failure, backoff_s: 0.5, backoff_max_s: 10.0, max_restarts: 5, stable_s: 30.0}

security:                     # TLS + mTLS + user/password + deny-by-default ACL on every router
  enabled: true
  certs_dir: certs/uris       # relative to this file; made by `o2ca2 deploy certs` (0600 keys)

hosts:
  onboard:                    # the robot's computer: hardware (simulated) and control
    address: 10.0.0.1
    port: 7447
    security: {allow: [command]}          # its controllers command the thrusters
    objects:
      - {name: motor_x1, class: "simulator.objects:MotorDriverDevice", group: simulator,
         parameters: {thruster: x1}}
      - {name: motor_x2, class: "simulator.objects:MotorDriverDevice", group: simulator,
         parameters: {thruster: x2}}
      - {name: motor_z1, class: "simulator.objects:MotorDriverDevice", group: simulator,
         parameters: {thruster: z1}}
      - {name: motor_z2, class: "simulator.objects:MotorDriverDevice", group: simulator,
         parameters: {thruster: z2}}
      - {name: water_sensors, class: "simulator.objects:WaterSensorsDevice", group: simulator}
      - {name: ground_truth, class: "simulator.objects:GroundTruthDevice", group: simulator}
      # each camera's frame thread publishes a frame as the simulator takes it; the periodic
      # step is only the fallback for a stopped frame thread, so it polls once per camera tick
      # (80 ms) instead of the IDL's 20 ms: a stalled vCPU (up to ~9.5 ms) made it miss its
      # deadline while doing nothing (docs/results/target-following-deployed.md §27)
      - {name: camera_forward, class: "simulator.objects:CameraDevice", group: simulator,
         parameters: {camera: forward}, period: 0.08}
      - {name: camera_downward, class: "simulator.objects:CameraDevice", group: simulator,
         parameters: {camera: downward}, period: 0.08}
      # last of its group (a host starts its periodic threads once it has served every object).
      # Its thread runs every 20 ms, two 10 ms physics steps each (the IDL's 0.01 s is one): this
      # virtual machine stalls a vCPU up to ~9.5 ms now and then, which made a 10 ms thread miss
      # its deadline 0-2 times a run (docs/performance.md, "A 20 ms simulator thread")
      - {name: simulator, class: "simulator.objects:SimulatorObject", group: simulator,
         period: 0.02}

      - {name: thruster_x1, class: "objects.actuators.thruster:Thruster",
         parameters: {motor: motor_x1}, depends_on: [motor_x1]}
      - {name: thruster_x2, class: "objects.actuators.thruster:Thruster",
         parameters: {motor: motor_x2}, depends_on: [motor_x2]}
      - {name: thruster_z1, class: "objects.actuators.thruster:Thruster",
         parameters: {motor: motor_z1}, depends_on: [motor_z1]}
      - {name: thruster_z2, class: "objects.actuators.thruster:Thruster",
         parameters: {motor: motor_z2}, depends_on: [motor_z2]}
      - {name: water_leakage, class: "objects.sensors.water_leakage:WaterLeakage",
         parameters: {sensors: water_sensors}, depends_on: [water_sensors]}

      - name: low_level_controller
        class: "objects.controllers.low_level_controller:LowLevelController"
        parameters: {localization: localization, water_leakage: water_leakage}
        depends_on: [thruster_x1, thruster_x2, thruster_z1, thruster_z2, water_leakage]
      - {name: sonql_x, class: "objects.controllers.sonql_behaviour:SonqlBehaviour",
         parameters: {dof: x}}
      - {name: sonql_yaw, class: "objects.controllers.sonql_behaviour:SonqlBehaviour",
         parameters: {dof: yaw}}
      - name: high_level_controller
        class: "objects.controllers.high_level_controller:HighLevelController"
        parameters: {localization: localization, target_tracking: target_tracking,
                     low_level: low_level_controller, sonql_x: sonql_x, sonql_yaw: sonql_yaw}
        depends_on: [low_level_controller, sonql_x, sonql_yaw, target_tracking, localization]

  vision:                     # image processing: publishes and answers, commands nothing
    address: 10.0.0.2
    port: 7447
    security: {allow: []}
    objects:                  # both process every camera frame (12.5 Hz) once, as soon as it
      # arrives (the thesis's grabber woke the thread per frame); their periodic step only takes
      # a frame the frame thread missed and notices a silent camera, so it runs every 0.2 s
      # rather than the IDL's 0.08 s: docs/results/target-following-deployed.md
      - {name: target_tracking, class: "objects.sensors.target_tracking.service:TargetTrackingObject",
         parameters: {camera: camera_forward}, depends_on: [camera_forward], period: 0.2}
      - {name: localization, class: "objects.sensors.localization.service:LocalizationObject",
         parameters: {camera: camera_downward}, depends_on: [camera_downward], period: 0.2}

  supervision:                # the operator's computer: architecture control and teleoperation
    address: 10.0.0.3
    port: 7447
    security: {allow: [command, supervise]}
    objects:                  # the supervision console joins here when it exists
      # `o2ca2 launch deployments/uris.yaml --headless`: the fixed target-following scenario of
      # the main job (learn X, then yaw, each with its tests; follow a moving target; the push;
      # report); the launch ends when it has written its report (runs/target-following/).
      - {name: scenario, class: "objects.supervision.scenario:TargetFollowingScenario",
         scenario: true,
         depends_on: [high_level_controller, low_level_controller, simulator, ground_truth]}
