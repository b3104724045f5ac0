// A C interface over libfuzzylite 6.0 for the comparison bench (src/fuzzylite.rs): load an
// engine from FLL text, evaluate it on an input vector, free it. No exception crosses the
// C boundary: a failed load returns NULL with the message copied into the caller's
// buffer.

#include <fl/Headers.h>

#include <cstddef>
#include <cstring>
#include <exception>
#include <string>

namespace {

void copy_message(const std::string& message, char* buffer, std::size_t size) {
    if (buffer == NULL || size == 0) {
        return;
    }
    std::size_t n = message.size() < size - 1 ? message.size() : size - 1;
    std::memcpy(buffer, message.data(), n);
    buffer[n] = '\0';
}

}  // namespace

extern "C" {

// The engine of `fll`, ready to process, or NULL with the reason in `error`.
void* fcl_fuzzylite_load(const char* fll, char* error, std::size_t error_size) {
    try {
        fl::FllImporter importer;
        fl::Engine* engine = importer.fromString(fll);
        std::string status;
        if (!engine->isReady(&status)) {
            delete engine;
            copy_message("the engine is not ready: " + status, error, error_size);
            return NULL;
        }
        return engine;
    } catch (const std::exception& e) {
        copy_message(e.what(), error, error_size);
        return NULL;
    }
}

// The number of input and output variables of `engine`.
std::size_t fcl_fuzzylite_inputs(const void* engine) {
    return static_cast<const fl::Engine*>(engine)->numberOfInputVariables();
}

std::size_t fcl_fuzzylite_outputs(const void* engine) {
    return static_cast<const fl::Engine*>(engine)->numberOfOutputVariables();
}

// Sets the inputs (as many as the engine has), processes, reads the outputs. Returns 0, or
// 1 when fuzzylite threw (the outputs are then NaN).
int fcl_fuzzylite_evaluate(void* handle, const double* input, double* output) {
    fl::Engine* engine = static_cast<fl::Engine*>(handle);
    try {
        for (std::size_t i = 0; i < engine->numberOfInputVariables(); ++i) {
            engine->getInputVariable(i)->setValue(input[i]);
        }
        engine->process();
        for (std::size_t k = 0; k < engine->numberOfOutputVariables(); ++k) {
            output[k] = engine->getOutputVariable(k)->getValue();
        }
        return 0;
    } catch (const std::exception&) {
        for (std::size_t k = 0; k < engine->numberOfOutputVariables(); ++k) {
            output[k] = fl::nan;
        }
        return 1;
    }
}

void fcl_fuzzylite_free(void* engine) {
    delete static_cast<fl::Engine*>(engine);
}

}  // extern "C"
