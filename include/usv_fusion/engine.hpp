#pragma once
// Entry header of the engine layer: FusionEngine (typed samples in, NavState out; docs/design.md,
// Data flow). The layer lives in engine/:
//   engine/fusion_engine.hpp      the orchestrator (BasicFusionEngine, FusionEngine, PaperFusionEngine)
//   engine/time_base.hpp          the time decision per sample
//   engine/propagator.hpp         IMU hold, timeout split, process noise (eqs. 6-11)
//   engine/imu_batch.hpp          consecutive IMU intervals as one predict
//   engine/imu_leveller.hpp       the 3-D form of eq. 1
//   engine/gps_policy.hpp         GPS usability, R, epochs, plausibility
//   engine/compass_policy.hpp     one heading type per compass, magnetic variation
//   engine/initialiser.hpp        confirmed fixes -> initial state
//   engine/aid_source.hpp         one aiding source: its gated channel, outcomes, counters
//   engine/gated_channel.hpp      gate, rejection runs, resets (eq. 5 rows)
//   engine/measurement_time.hpp   when a GPS sentence was measured
//   engine/history.hpp            the recent past, for late measurements
//   engine/nav_state_builder.hpp  NavState and its flags
//   engine/counters.hpp           SampleOutcome, EngineCounters, the counter table
//   engine/instances.hpp          the engines usv_fusion::engine compiles once
//   engine/config/                EngineConfig, its schema, validation, YAML loader and presets
#include "usv_fusion/engine/fusion_engine.hpp"
