#pragma once
// The plant's period. Both plants (the reduced LIPM plant and the Simbody robot) step at 1 kHz;
// the MPC's tick constraints, the CoM reference, the whole-body controller and the tools count
// time in these ticks, so their defaults all come from here.

namespace walk {

inline constexpr double kPlantPeriod = 0.001;  ///< [s] one plant tick (1 kHz)

}  // namespace walk
