//! fuzzylite 6.0 (libfuzzylite, Debian `libfuzzylite-dev`) through the C++ shim of
//! `shim/fuzzylite.cpp`: an engine loaded from FLL text, evaluated one point at a time as
//! fuzzylite's own `process` does it.

use std::ffi::{CStr, CString, c_char, c_int, c_void};

unsafe extern "C" {
    fn fcl_fuzzylite_load(fll: *const c_char, error: *mut c_char, error_size: usize)
    -> *mut c_void;
    fn fcl_fuzzylite_inputs(engine: *const c_void) -> usize;
    fn fcl_fuzzylite_outputs(engine: *const c_void) -> usize;
    fn fcl_fuzzylite_evaluate(engine: *mut c_void, input: *const f64, output: *mut f64) -> c_int;
    fn fcl_fuzzylite_free(engine: *mut c_void);
}

/// Why fuzzylite did not load a model.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
pub enum LoadError {
    /// The FLL text has a NUL byte, which a C string cannot hold.
    #[error("the FLL text contains a NUL byte")]
    Nul,
    /// fuzzylite refused the text (its exception's message, or why the engine is not
    /// ready).
    #[error("fuzzylite: {0}")]
    Fuzzylite(String),
    /// The engine's variable counts are not the ones asked for.
    #[error(
        "the engine has {inputs} inputs and {outputs} outputs, not {want_inputs} and {want_outputs}"
    )]
    Shape {
        /// The engine's inputs.
        inputs: usize,
        /// The engine's outputs.
        outputs: usize,
        /// The inputs asked for.
        want_inputs: usize,
        /// The outputs asked for.
        want_outputs: usize,
    },
}

/// fuzzylite threw while processing a point.
#[derive(Debug, Clone, Copy, PartialEq, Eq, thiserror::Error)]
#[error("fuzzylite threw an exception while processing the point")]
pub struct EvaluationError;

/// A fuzzylite engine of `I` inputs and `O` outputs, owned (freed on drop). Not `Sync`:
/// fuzzylite keeps the values in the engine.
#[derive(Debug)]
pub struct Fuzzylite<const I: usize, const O: usize> {
    engine: *mut c_void,
}

impl<const I: usize, const O: usize> Fuzzylite<I, O> {
    /// Loads `fll` with `fl::FllImporter` and checks the engine is ready and of `I`
    /// inputs and `O` outputs.
    ///
    /// # Errors
    /// [`LoadError`] says why not.
    pub fn load(fll: &str) -> Result<Self, LoadError> {
        let text = CString::new(fll).map_err(|_| LoadError::Nul)?;
        let mut error = [0 as c_char; 512];
        // SAFETY: `text` is a NUL-terminated string and `error` a buffer of the length
        // passed; the shim copies at most that many bytes, NUL included, and keeps
        // neither pointer.
        let engine = unsafe { fcl_fuzzylite_load(text.as_ptr(), error.as_mut_ptr(), error.len()) };
        if engine.is_null() {
            // SAFETY: the shim wrote a NUL-terminated message into `error`.
            let message = unsafe { CStr::from_ptr(error.as_ptr()) };
            return Err(LoadError::Fuzzylite(message.to_string_lossy().into_owned()));
        }
        let loaded = Fuzzylite { engine };
        // SAFETY: `engine` is a live engine returned by the shim.
        let (inputs, outputs) =
            unsafe { (fcl_fuzzylite_inputs(engine), fcl_fuzzylite_outputs(engine)) };
        if (inputs, outputs) != (I, O) {
            return Err(LoadError::Shape {
                inputs,
                outputs,
                want_inputs: I,
                want_outputs: O,
            });
        }
        Ok(loaded)
    }

    /// The outputs at `input`, as fuzzylite's `Engine::process` computes them.
    ///
    /// # Errors
    /// [`EvaluationError`] when fuzzylite threw.
    pub fn evaluate(&mut self, input: &[f64; I]) -> Result<[f64; O], EvaluationError> {
        let mut output = [f64::NAN; O];
        // SAFETY: the engine has `I` inputs and `O` outputs (checked at load), which the
        // shim reads and writes; it keeps neither pointer.
        let threw =
            unsafe { fcl_fuzzylite_evaluate(self.engine, input.as_ptr(), output.as_mut_ptr()) };
        if threw == 0 {
            Ok(output)
        } else {
            Err(EvaluationError)
        }
    }
}

impl<const I: usize, const O: usize> Drop for Fuzzylite<I, O> {
    fn drop(&mut self) {
        // SAFETY: the engine was returned by the shim's load and is freed once, here.
        unsafe { fcl_fuzzylite_free(self.engine) }
    }
}
