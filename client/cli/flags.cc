// The shared flags' definitions.
#include "cli/flags.h"

#include "absl/strings/str_cat.h"
#include "shuttle/base/bounded_file.h"

namespace shuttle::cli {

std::string UnitHelp(const char* what, Quantity quantity) {
  return absl::StrCat(what, " [", CanonicalUnit(quantity), "; ", AcceptedUnits(quantity), "]");
}

absl::StatusOr<std::string> ReadFlagFile(const char* flag, const std::string& path) {
  return base::ReadBoundedFile(path, kMaxFlagFileBytes, absl::StrCat(flag, ":"));
}

void AddStageFlags(CLI::App* command, StageFlags* flags) {
  command->add_option("--stage", flags->stage, "a stage configured on the server");
  command->add_option("--motor", flags->motor, "a motor of the server's catalogue");
  command
      ->add_option("--load", flags->load,
                   UnitHelp("load on the platform, e.g. 40lb", Quantity::kMass))
      ->type_name("MASS");
  // The stage model's overrides (the server's stage otherwise; `describe`
  // prints the effective stage).
  const struct {
    const char* name;
    std::string* value;
    const char* what;
    Quantity quantity;
    const char* type;
  } quantities[] = {
      {"--lead", &flags->lead, "ball-screw lead per revolution, e.g. 10mm", Quantity::kLength,
       "LENGTH"},
      {"--platform-mass", &flags->platform_mass, "moving platform's mass, e.g. 4kg",
       Quantity::kMass, "MASS"},
      {"--screw-diameter", &flags->screw_diameter, "ball-screw diameter, e.g. 16mm",
       Quantity::kLength, "LENGTH"},
      {"--screw-length", &flags->screw_length, "ball-screw length, e.g. 500mm", Quantity::kLength,
       "LENGTH"},
      {"--travel", &flags->travel, "the stage's usable travel, 0: not limited, e.g. 300mm",
       Quantity::kLength, "LENGTH"},
      {"--max-speed", &flags->max_speed, "the motor's speed limit, e.g. 4000rpm", Quantity::kSpeed,
       "SPEED"},
  };
  for (const auto& q : quantities) {
    command->add_option(q.name, *q.value, UnitHelp(q.what, q.quantity))->type_name(q.type);
  }
  command->add_option("--rail-friction", flags->rail_friction,
                      "rail friction coefficient [-], e.g. 0.01");
  command->add_option("--encoder-counts", flags->encoder_counts,
                      "encoder counts per motor revolution [counts/rev], e.g. 6400");
  // What a custom stage otherwise inherits from its base (listed as assumed).
  command->add_option("--viscous-damping", flags->viscous_damping,
                      "viscous damping at the motor shaft [N m s/rad], e.g. 0.001");
  command
      ->add_option("--screw-efficiency", flags->screw_efficiency,
                   UnitHelp("ball-screw efficiency, e.g. 90%", Quantity::kFraction))
      ->type_name("FRACTION");
  command
      ->add_option("--torque-floor", flags->torque_floor,
                   UnitHelp("the torque the motor keeps at any speed, e.g. 0.1Nm",
                            Quantity::kTorque))
      ->type_name("TORQUE");
  command->add_option("--coupling-inertia", flags->coupling_inertia,
                      "coupling inertia [kg m^2], e.g. 1e-5");
  command->add_option("--rotor-inertia", flags->rotor_inertia,
                      "the motor's rotor inertia [kg m^2], e.g. 1.5e-4");
  command->add_option("--screw-density", flags->screw_density,
                      "ball-screw material density [kg/m^3] (its inertia), e.g. 7850");
}

void AddOptionFlags(CLI::App* command, PlanOptionFlags* flags) {
  command->add_option("--mode", flags->mode, "planner mode: paper (default) or physical");
  command->add_option("--torque-level", flags->torque_level,
                      "motor curve: peak (default) or rated");
  command->add_flag("--no-friction", flags->no_friction,
                    "plan without Coulomb and viscous friction");
  command->add_option("--nodes", flags->nodes, "samples per cycle, [8, 20000]; 0: 200");
  command
      ->add_option("--dwell", flags->dwell,
                   UnitHelp("vendor dwell after each move, default 1ms", Quantity::kTimeMs))
      ->type_name("TIME");
  command
      ->add_option("--move-done-delay", flags->move_done_delay,
                   UnitHelp("extra delay after each move's Move Done, default 0",
                            Quantity::kTimeMs))
      ->type_name("TIME");
  command
      ->add_option("--ras-delay", flags->ras_delay,
                   UnitHelp("the drive's RAS jerk-limit delay per move, [0, 60] ms; default: "
                            "the axis's, else 3ms, and the band spans 0 to 10ms",
                            Quantity::kTimeMs))
      ->type_name("TIME");
  command
      ->add_option("--move-done-verify", flags->move_done_verify,
                   UnitHelp("the drive's Move Done verify time, [0, 1000] ms; default: the "
                            "axis's, else 10ms, and the band spans 0 to 20ms",
                            Quantity::kTimeMs))
      ->type_name("TIME");
  command
      ->add_option("--in-range-window", flags->in_range_window,
                   "the drive's Move Done In Range window [counts], [1, 100000]; default: the "
                   "axis's, else 10")
      ->type_name("COUNTS");
  command
      ->add_option("--per-move-overhead", flags->per_move_overhead,
                   UnitHelp("replace the modelled per-move overhead (RAS, Move Done, delay) as a "
                            "whole, e.g. with a calibrated value; the band collapses to it",
                            Quantity::kTimeMs))
      ->type_name("TIME");
  command
      ->add_option("--thermal-time-constant", flags->thermal_time_constant,
                   UnitHelp("motor heating time constant of the thermal check, default 600s",
                            Quantity::kDurationS))
      ->type_name("TIME");
  command->add_option("--motor-constant", flags->motor_constant,
                      "motor constant K_m = k_t/sqrt(R) of the energy estimate [N m/sqrt(W)], "
                      "default 0.2");
  command->add_option("--regen-efficiency", flags->regen_efficiency,
                      "share of returned power the supply recovers [-], default 0.8");
  command
      ->add_option("--tracking-limit", flags->tracking_limit,
                   "the axis's following-error limit [counts] a recommendation keeps 80 % "
                   "clear of; default 3200 (the virtual stage's)")
      ->type_name("COUNTS");
}

void AddMotionFlags(CLI::App* command, GoalFlags* goal) {
  command
      ->add_option("--stroke", goal->stroke,
                   UnitHelp("one-way stroke, e.g. 4cm", Quantity::kLength))
      ->type_name("LENGTH");
  command
      ->add_option("--rate", goal->rate, UnitHelp("cycle rate, e.g. 2hz, or max", Quantity::kRate))
      ->type_name("RATE");
  command->add_option("--counts", goal->counts, "vendor distance [counts], one way")
      ->type_name("COUNTS");
  command
      ->add_option("--vel-limit", goal->vel_limit,
                   UnitHelp("vendor velocity limit, e.g. 3000rpm", Quantity::kSpeed))
      ->type_name("SPEED");
  command
      ->add_option("--acc-limit", goal->acc_limit,
                   UnitHelp("vendor acceleration limit, e.g. 299880rpm/s", Quantity::kAcceleration))
      ->type_name("ACCEL");
  command->add_flag("--allow-shorter-stroke", goal->allow_shorter_stroke,
                    "fixed rate: when the motor cannot keep the rate at the stroke, keep the rate "
                    "and give up stroke (the paper's branch) instead of failing with OUT_OF_RANGE");
  command
      ->add_option("--duty", goal->duty,
                   "max rate: 'continuous' (RMS torque within the rated curve indefinitely) or "
                   "a run's length from cold, e.g. 2h [s; s, ms, min, h]")
      ->type_name("DUTY");
}

}  // namespace shuttle::cli
