//! Actuator loads from static and quasi-static equilibrium. (in progress)
