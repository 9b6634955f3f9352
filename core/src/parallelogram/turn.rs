//! Turning on the rotating foot pads (seed 000 §7.1). (in progress)
