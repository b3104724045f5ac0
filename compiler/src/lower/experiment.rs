//! Lowering the data blocks (VEHICLE, ROAD, CONTROLLER, SIMULATION, EXPERIMENT) to the
//! runtime's plain configuration types, with diagnostics as precise as the fuzzy blocks'.

pub(crate) mod suggest;
