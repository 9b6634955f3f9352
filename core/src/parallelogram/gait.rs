//! The static gait of Fig. 10. (in progress)
