#pragma once
// Entry header of the engine layer: FusionEngine (typed samples in, NavState out; DESIGN.md data
// flow). The layer lives in engine/:
//   engine/fusion_engine.hpp      the orchestrator (BasicFusionEngine, FusionEngine, PaperFusionEngine)
//   engine/time_base.hpp          the time decision per sample
//   engine/propagator.hpp         IMU hold, timeout split, process noise (eqs. 6-11)
//   engine/imu_leveller.hpp       the 3-D form of eq. 1
//   engine/gps_policy.hpp         GPS usability, R, epochs, plausibility
//   engine/compass_policy.hpp     one heading type per compass, magnetic variation
//   engine/initialiser.hpp        confirmed fixes -> initial state
//   engine/gated_channel.hpp      gate, rejection runs, resets (eq. 5 rows)
//   engine/nav_state_builder.hpp  NavState and its flags
//   engine/counters.hpp           SampleOutcome, EngineCounters
//   engine/config/engine_config.hpp, config_schema.hpp, config_validation.hpp, config_yaml.hpp   configuration
#include "usv_fusion/engine/fusion_engine.hpp"
