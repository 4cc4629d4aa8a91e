//! FMI 2.0's words in a message, in FMI 3.0's: the glue, its instance and the models word their messages
//! once, in FMI 2.0's terms (function names, base types, states); a message to an FMI 3.0 host passes
//! through [`translate`] on its way out ([`crate::logging::Sink::send`]), so that it names the functions,
//! types and states that host knows.

use std::borrow::Cow;

/// FMI 2.0's word and FMI 3.0's, most specific first (a later pair never rewrites an earlier one's result).
const WORDS: &[(&str, &str)] = &[
    ("fmi2Instantiate", "fmi3InstantiateCoSimulation"),
    ("fmi2SetupExperiment", "fmi3EnterInitializationMode"),
    ("fmi2GetReal", "fmi3GetFloat64"),
    ("fmi2SetReal", "fmi3SetFloat64"),
    ("fmi2GetInteger", "fmi3GetInt32"),
    ("fmi2SetInteger", "fmi3SetInt32"),
    ("fmi2DeSerializeFMUstate", "fmi3DeserializeFMUState"),
    ("fmi2Component", "fmi3Instance"),
    ("FMUstate", "FMUState"),
    ("fmi2", "fmi3"),
    ("fmuResourceLocation", "resourcePath"),
    ("fmuGUID", "instantiationToken"),
    ("of type Real", "of type Float64"),
    ("not Real", "not Float64"),
    ("of type Integer", "of type Int32"),
    ("not Integer", "not Int32"),
    ("stepComplete", "stepMode"),
];

/// `message` in FMI 3.0's words (unchanged, and not copied, when it has none of FMI 2.0's).
pub fn translate(message: &str) -> Cow<'_, str> {
    if !WORDS.iter().any(|(old, _)| message.contains(old)) {
        return Cow::Borrowed(message);
    }
    let mut text = message.to_string();
    for (old, new) in WORDS {
        if text.contains(old) {
            text = text.replace(old, new);
        }
    }
    Cow::Owned(text)
}

#[cfg(test)]
mod tests {
    use super::translate;

    #[test]
    fn fmi2_words_become_fmi3_words() {
        assert_eq!(
            translate("fmi2GetReal: value reference 1 (`method`) is of type Integer, not Real"),
            "fmi3GetFloat64: value reference 1 (`method`) is of type Int32, not Float64"
        );
        assert_eq!(
            translate("fmi2DoStep: a step of h = 1 s goes past stopTime = 0.5 s (fmi2SetupExperiment)"),
            "fmi3DoStep: a step of h = 1 s goes past stopTime = 0.5 s (fmi3EnterInitializationMode)"
        );
        assert_eq!(translate("fmi2Instantiate: fmuGUID is NULL"), "fmi3InstantiateCoSimulation: instantiationToken is NULL");
        assert_eq!(translate("not allowed in state stepComplete"), "not allowed in state stepMode");
        assert!(matches!(translate("fmi3DoStep: nothing to change"), std::borrow::Cow::Borrowed(_)));
    }
}
