# Parameters of rotor_vib_node (ros2 run rotor_vib_node rotor_vib_node --ros-args --params-file THIS).
# Every entry is validated at start-up; a bad value stops the node with a message naming it.
rotor_vib_node:
  ros__parameters:
    rotor_config: ""                  # rotor YAML path; "" = the packaged config/gas_generator.yaml
    output_sample_rate_hz: 25000.0    # published sample rate (anti-aliased), Hz
    internal_step_s: 2.0e-5           # Newmark step (at most; divides the output period); 5e-6 for
                                      # bearing-defect envelopes to 5 % (doc/faults.md "Faults"), ~4x the cost
    engine: auto                      # auto: modal (exponential) with sensors, reduced Newmark without
    publish_period_s: 0.02            # one batch message per output topic every 20 ms
    status_rate_hz: 2.0               # rotor/status rate, Hz
    twist_topic: aircraft/twist       # geometry_msgs/TwistStamped, REP-103 body frame
    spool_speed_topic: engine/spool_speed
    spool_speed_source: float64       # float64 (std_msgs/Float64) or joint_state (sensor_msgs/JointState)
    spool_speed_unit: rpm             # unit of the Float64 input: rpm, rad_s or percent (of rated_speed_rpm)
    spool_joint_name: gas_generator   # JointState joint whose velocity (rad/s) is the spool speed
    rated_speed_rpm: 45000.0          # 100 % spool speed
    initial_speed_rpm: 0.0            # speed until the first spool-speed message
    stale_timeout_s: 0.5              # inputs older than this are reported stale
    maneuver_model: consistent        # consistent (derived from eqs. 1-3) or paper (eqs. 5-9 as printed)
    rotor_frame_id: rotor
    body_frame_id: base_link
    accel_topic: aircraft/accel       # geometry_msgs/AccelStamped at the CG (specific force, m/s^2; angular
                                      # acceleration, rad/s^2); while fresh, the maneuver loads come from
                                      # it; "" = twist-derived loads only
    engine_position_m: [0.0, 0.0, 0.0]  # rotor frame origin relative to the CG, REP-103 body frame, m
    faults_file: ""                   # YAML with a `faults:` list set at start-up (doc/faults.md "Faults"); "" = none
    faults_yaml: ""                   # or the list inline, e.g. "[{type: oil_loss, location: left, onset_s: 5}]";
                                      # at run time: the ~/set_faults service (rotor_vib_msgs/srv/SetFaults)
    rub_stations: ""                  # stations where ~/set_faults may inject a rub, comma-separated (e.g. "disk2")
    crack_stations: ""                # likewise for a crack (the shaft element starting at the station)
    sensors_file: ""                  # YAML with a `sensors:` mapping (doc/sensors.md "Sensors"; e.g. the scenario
                                      # config/scenarios/sensors/casing_25k6.yaml); "" = no rotor/sensors
    sensors_yaml: ""                  # or the mapping inline; the sensor rate sets the internal step, so
                                      # output_sample_rate_hz must be a whole number of steps (5120 at 25.6 kHz)
    casing_model: ""                  # "" = the rotor file's; "flexible" puts its casings in (accelerometers)
