# shuttled config for a custom stage: a 10 mm-lead ball screw, a 4 kg
# platform and a motor of its own (its torque-speed curve, 4000 rpm), served
# as one virtual (simulated) axis. Run it with
#   build/server/shuttled --config deploy/examples/custom-stage.yaml
# Keys: server/config.h; every stage key with its unit, default and range:
# the README's "Stage config". Unknown keys are errors that list the valid
# ones. tests/server/config_test.cc parses this file.
#
# The motor below is an illustration, not a real product: replace its curve
# and facts with the manufacturer's data sheet before trusting a plan.

listen: 127.0.0.1:50051   # host:port to serve on; a non-loopback address needs tls
run_db: shuttle-runs.db   # SQLite file of the run records (created when missing)
motor_files: []           # motor CSV files (planner/motors/README.md) added to the catalogue

stages:
  # The stage's name: what axes[].stage and a request's stage.stage_name use.
  # Each stage starts as the reference stage; a key left out keeps its value.
  custom-10mm:
    motor:
      # catalog_name: my-motor   # a catalogue motor instead (embedded, or my-motor.csv in
      #                          # motor_files); the keys below would then override its facts
      peak:                      # peak (intermittent) torque-speed curve: [rpm], [N m];
                                 # speeds strictly increasing from 0, linear in between,
                                 # no torque past the last point
        - {speed_rpm: 0, torque_n_m: 4.0}
        - {speed_rpm: 2500, torque_n_m: 4.0}
        - {speed_rpm: 3500, torque_n_m: 2.8}
        - {speed_rpm: 4000, torque_n_m: 1.6}
      rated:                     # continuous torque-speed curve (optional; thermal checks and
                                 # rated-torque plans): [rpm], [N m]
        - {speed_rpm: 0, torque_n_m: 1.6}
        - {speed_rpm: 3000, torque_n_m: 1.4}
        - {speed_rpm: 4000, torque_n_m: 1.0}
      rotor_inertia_kg_m2: 1.2e-4  # [kg m^2] rotor inertia, from the data sheet
      max_speed_rpm: 4000          # [rpm] the planner's speed cap (and the virtual axis's)
      encoder_counts_per_rev: 8000 # [counts/rev] encoder resolution: the unit of distance_counts
      notes: "Example motor for deploy/examples/custom-stage.yaml; not manufacturer data."
    screw:
      lead_m: 0.010              # [m/rev] platform travel per motor revolution
      diameter_m: 0.016          # [m] screw diameter (for its inertia)
      length_m: 0.50             # [m] screw length (for its inertia)
      density_kg_m3: 7850        # [kg/m^3] screw material (steel)
      # inertia_kg_m2: 2.5e-5    # [kg m^2] catalogue screw inertia; replaces the geometry above
      efficiency: 0.90           # [-] screw efficiency, in [0.01, 1]
    platform_mass_kg: 4.0        # [kg] moving platform (carriage, table)
    load_kg: 0                   # [kg] carried on the platform; an axis's load_kg overrides it
    coupling_inertia_kg_m2: 1.0e-5     # [kg m^2] coupling between motor and screw
    rail_friction_coefficient: 0.003   # [-] rail friction mu: Coulomb torque from the moving mass
    viscous_damping_n_m_s_per_rad: 0.01  # [N m s/rad] viscous friction at the motor shaft
    gravity_m_s2: 9.81           # [m/s^2] for the rail's normal force (horizontal axis)
    torque_floor_n_m: 0.1        # [N m] least net accelerating torque the model assumes at
                                 # any speed (the floor under curve minus friction)
    travel_m: 0.40               # [m] usable one-way travel; 0 = not limited
    # Measured values (from Identify) that replace the models; leave out until measured:
    # effective_inertia_kg_m2: 4.0e-4  # [kg m^2] measured I_eff: replaces the sum of the parts
    # coulomb_torque_n_m: 0.02         # [N m] measured Coulomb torque: replaces the rail friction's

axes:
  - name: axis0                  # the axis name requests use
    backend: virtual             # virtual (simulated physics) | clearpath (a Teknic drive)
    stage: custom-10mm           # reference, or one of `stages` above
    load_kg: 0                   # [kg] on the platform; overrides the stage's load_kg
    virtual:
      clock: realtime            # realtime | accelerated (as fast as the host runs)
      servo_rate_hz: 10000       # [Hz] servo and integration rate, in [1000, 100000]
      telemetry_rate_hz: 1000    # [Hz] telemetry sampling, in (0, servo_rate_hz]
      tracking_limit_counts: 4000  # [counts] following error that trips the drive (half a rev)
      in_range_window_counts: 10 # [counts] Move Done's In Range window, in [1, 100000]
      move_done_verify_ms: 10    # [ms] time in that window before Move Done, in [0, 1000]
      ras_delay_ms: 3            # [ms] RAS jerk-limit delay, in [0, 60]
      travel_margin_m: 0.001     # [m] slack past [0, travel_m] before a travel-limit fault
      max_vel_limit_rpm: 0       # [rpm] highest velocity limit a move may ask; 0 = max_speed_rpm
      max_acc_limit_rpm_s: 0     # [rpm/s] highest acceleration limit; 0 = ten times the
                                 # stage's acceleration at standstill (torque / I_eff)
