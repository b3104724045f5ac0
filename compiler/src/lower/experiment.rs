//! Lowering the data blocks (VEHICLE, ROAD, CONTROLLER, SIMULATION, EXPERIMENT) to the
//! runtime's plain configuration types, with diagnostics as precise as the fuzzy blocks'.

#[allow(dead_code)] // TEMP(H6): used once the entry point lands
pub(crate) mod block;
pub(crate) mod suggest;
#[allow(dead_code)] // TEMP(H6): used once the entry point lands
pub(crate) mod values;
