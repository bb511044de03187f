//! The shared libraries export exactly the 34 FMI 2.0 co-simulation functions:
//! fmpy and fmusim refuse a .so missing any of them, and anything else exported is namespace
//! pollution a master's process has to live with (e.g. fmi-sys's `callback_log`).
//!
//! Uses `nm -D --defined-only` (binutils) on the staged .so that `fmu-build` packed.

use animalopter_test_kit::fmu_so::{shared_library, MODEL_IDENTIFIERS};

/// FMI 2.0: 25 common functions and 9 co-simulation functions (fmi2Functions.h).
const FMI2_CS_FUNCTIONS: [&str; 34] = [
    "fmi2GetTypesPlatform",
    "fmi2GetVersion",
    "fmi2SetDebugLogging",
    "fmi2Instantiate",
    "fmi2FreeInstance",
    "fmi2SetupExperiment",
    "fmi2EnterInitializationMode",
    "fmi2ExitInitializationMode",
    "fmi2Terminate",
    "fmi2Reset",
    "fmi2GetReal",
    "fmi2GetInteger",
    "fmi2GetBoolean",
    "fmi2GetString",
    "fmi2SetReal",
    "fmi2SetInteger",
    "fmi2SetBoolean",
    "fmi2SetString",
    "fmi2GetFMUstate",
    "fmi2SetFMUstate",
    "fmi2FreeFMUstate",
    "fmi2SerializedFMUstateSize",
    "fmi2SerializeFMUstate",
    "fmi2DeSerializeFMUstate",
    "fmi2GetDirectionalDerivative",
    "fmi2SetRealInputDerivatives",
    "fmi2GetRealOutputDerivatives",
    "fmi2DoStep",
    "fmi2CancelStep",
    "fmi2GetStatus",
    "fmi2GetRealStatus",
    "fmi2GetIntegerStatus",
    "fmi2GetBooleanStatus",
    "fmi2GetStringStatus",
];

/// (symbol type, name) of every defined dynamic symbol.
fn dynamic_symbols(id: &str) -> Vec<(String, String)> {
    let so = shared_library(id);
    let output = std::process::Command::new("nm")
        .args(["-D", "--defined-only"])
        .arg(&so)
        .output()
        .expect("running nm (binutils)");
    assert!(output.status.success(), "nm failed on {}", so.display());
    String::from_utf8(output.stdout)
        .unwrap()
        .lines()
        .filter_map(|line| {
            // "<address> <type> <name>"
            let mut fields = line.split_whitespace();
            let _address = fields.next()?;
            let kind = fields.next()?.to_owned();
            let name = fields.next()?.to_owned();
            Some((kind, name))
        })
        .collect()
}

#[test]
fn exports_exactly_the_34_fmi2_functions() {
    for id in MODEL_IDENTIFIERS {
        let symbols = dynamic_symbols(id);
        let mut fmi: Vec<&str> = symbols
            .iter()
            .filter(|(_, name)| name.starts_with("fmi2"))
            .map(|(_, name)| name.as_str())
            .collect();
        fmi.sort_unstable();
        let mut expected = FMI2_CS_FUNCTIONS.to_vec();
        expected.sort_unstable();
        assert_eq!(
            fmi, expected,
            "{id}: fmi2* exports differ from the 34 CS functions"
        );
        for (kind, name) in symbols.iter().filter(|(_, n)| n.starts_with("fmi2")) {
            assert_eq!(kind, "T", "{id}: {name} is not a function in .text");
        }
        let others: Vec<&(String, String)> = symbols
            .iter()
            .filter(|(_, name)| !name.starts_with("fmi2"))
            .collect();
        println!(
            "{id}: {} fmi2 functions; other defined dynamic symbols: {others:?}",
            fmi.len()
        );
        assert!(
            others.is_empty(),
            "{id} exports symbols besides the FMI API: {others:?}"
        );
    }
}
