//! What each setting key means and which unit its value takes, for hovers over keys.

/// The meaning of a key (case-insensitive), and its SI unit where it has one.
pub fn meaning(key: &str) -> Option<(&'static str, Option<&'static str>)> {
    let upper = key.to_ascii_uppercase();
    KEYS.iter()
        .find(|k| k.key == upper)
        .map(|k| (k.meaning, k.unit))
}

/// One documented key.
struct KeyDoc {
    key: &'static str,
    meaning: &'static str,
    unit: Option<&'static str>,
}

const fn doc(key: &'static str, meaning: &'static str, unit: Option<&'static str>) -> KeyDoc {
    KeyDoc { key, meaning, unit }
}

/// The keys of FUZZIFY, DEFUZZIFY and RULEBLOCK sections and of the data blocks.
const KEYS: &[KeyDoc] = &[
    doc(
        "RANGE",
        "the variable's universe `(lo .. hi)`: inputs are clamped to it if LOCK is set; integral defuzzifiers integrate over it",
        None,
    ),
    doc(
        "PARTITION",
        "terms spelled as an even partition of RANGE: triangles inside, shoulders at both ends",
        None,
    ),
    doc(
        "LOCK",
        "clamp the value to RANGE (inputs) or keep the previous value when no rule fires (outputs)",
        None,
    ),
    doc(
        "DESCRIPTION",
        "free text, kept by the formatter and the exporters",
        None,
    ),
    doc(
        "ENABLED",
        "whether the variable or rule block takes part in inference",
        None,
    ),
    doc(
        "METHOD",
        "the defuzzifier: COG, COGS, COA, MM, LM, RM, weighted average or sum",
        None,
    ),
    doc(
        "ACCU",
        "the accumulation (aggregation) S-norm: MAX, BSUM, NSUM, ...",
        None,
    ),
    doc(
        "DEFAULT",
        "the output's value when no rule fires (`nan` for none)",
        None,
    ),
    doc(
        "RESOLUTION",
        "samples of an integral defuzzifier over RANGE",
        None,
    ),
    doc(
        "WEIGHTED",
        "the weighted defuzzifier's type (Takagi-Sugeno or Tsukamoto)",
        None,
    ),
    doc(
        "AND",
        "the T-norm of `AND` in rule conditions: MIN, PROD, BDIF, ...",
        None,
    ),
    doc(
        "OR",
        "the S-norm of `OR` in rule conditions: MAX, ASUM, BSUM, ...",
        None,
    ),
    doc(
        "ACT",
        "the implication T-norm that cuts a consequent at the rule's degree",
        None,
    ),
    doc(
        "ACTIVATION",
        "which rules fire: General, First, Last, Threshold, Highest, Lowest, Proportional",
        None,
    ),
    doc("SPRUNG_MASS", "mass of the car body", Some("kg")),
    doc(
        "PITCH_INERTIA",
        "body moment of inertia about the pitch axis",
        Some("kg·m²"),
    ),
    doc(
        "ROLL_INERTIA",
        "body moment of inertia about the roll axis",
        Some("kg·m²"),
    ),
    doc(
        "CG_TO_FRONT_AXLE",
        "distance from the centre of gravity to the front axle",
        Some("m"),
    ),
    doc(
        "CG_TO_REAR_AXLE",
        "distance from the centre of gravity to the rear axle",
        Some("m"),
    ),
    doc(
        "TRACK",
        "distance between the left and right wheels",
        Some("m"),
    ),
    doc(
        "FRONT",
        "front corner: UNSPRUNG mass, SPRING and TYRE stiffness, DAMPER rate",
        Some("kg, N/m, N·s/m"),
    ),
    doc(
        "REAR",
        "rear corner (vehicle) or how the rear axle follows the front one (road)",
        None,
    ),
    doc(
        "PROFILE",
        "the road profile: FILTERED_WHITE_NOISE, SINE, BUMP or a CSV",
        None,
    ),
    doc(
        "LEFT_RIGHT",
        "how the right track relates to the left one",
        None,
    ),
    doc("NOISE", "the normalisation of the white noise", None),
    doc(
        "KP",
        "proportional gain on the corner's body velocity error",
        Some("N·s/m"),
    ),
    doc("KI", "integral gain", Some("N/m")),
    doc("KD", "derivative gain", Some("kg")),
    doc(
        "ALPHA",
        "fuzzy-PID: how far each gain moves per unit of its fuzzy increment, K' = K + α·ΔK",
        Some("N·s/m, N/m, kg"),
    ),
    doc(
        "SCALE",
        "input scaling k_e, k_ec from physical errors to the rule base's universe",
        Some("s/m, s²/m"),
    ),
    doc(
        "INPUT_RANGE",
        "the range the scaled inputs are clamped to",
        None,
    ),
    doc(
        "OUTPUT_SCALE",
        "fuzzy controller: force per unit of the rule base's output",
        Some("N"),
    ),
    doc("C_SKY", "skyhook damping rate", Some("N·s/m")),
    doc(
        "ERROR",
        "sign convention of the error: SETPOINT_MINUS_MEASURED or MEASURED_MINUS_SETPOINT",
        None,
    ),
    doc("WEIGHTS", "LQ cost weights", None),
    doc("INFORMATION", "what the LQ controller measures", None),
    doc(
        "EVALUATOR",
        "how the fuzzy map runs: ENGINE (exact) or TABLE (compiled lookup table)",
        None,
    ),
    doc("DURATION", "simulated time", Some("s")),
    doc("DISCARD", "initial time left out of the metrics", Some("s")),
    doc("STEP", "integration step of the plant", Some("s")),
    doc(
        "CONTROL_RATE",
        "rate of the controller's updates",
        Some("Hz"),
    ),
    doc(
        "SEED",
        "seed of the road noise (each run derives its own from it)",
        None,
    ),
    doc("VEHICLE", "the VEHICLE block the experiment drives", None),
    doc(
        "SIMULATION",
        "the SIMULATION block with the time settings",
        None,
    ),
    doc("ROADS", "the ROAD blocks of the grid", None),
    doc("SPEEDS", "the forward speeds of the grid", Some("m/s")),
    doc("CONTROLLERS", "the CONTROLLER blocks of the grid", None),
];

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn keys_are_found_case_insensitively_with_their_unit() {
        assert_eq!(meaning("sprung_mass").unwrap().1, Some("kg"));
        assert!(meaning("DEFAULT").unwrap().0.contains("no rule fires"));
        assert_eq!(meaning("NOT_A_KEY"), None);
    }
}
