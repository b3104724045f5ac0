//! The one interface between controllers and whatever computes a static map.
//!
//! A fuzzy-PID corner asks "given (e, ec), what are (dKp, dKi, dKd)?" once per control
//! step. The answer may come from the exact inference engine, a compiled lookup table or
//! generated firmware code; the controller does not care which. `&mut self` because some
//! engines keep state between calls (fuzzylite's lock-previous).

/// A map from a fixed number of inputs to a fixed number of outputs.
pub trait Evaluator: Send {
    /// Number of inputs `evaluate` reads.
    fn n_inputs(&self) -> usize;
    /// Number of outputs `evaluate` writes.
    fn n_outputs(&self) -> usize;
    /// Writes the outputs for `inputs` into `outputs`. Both slices have exactly the
    /// lengths above; implementations may panic otherwise (a programming error).
    fn evaluate(&mut self, inputs: &[f64], outputs: &mut [f64]);
    /// A fresh, independent copy, so that each corner of the car owns its own state.
    fn boxed_clone(&self) -> Box<dyn Evaluator>;
}
