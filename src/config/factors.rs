//! Sweep factors over any run setting: `[sweep.factors]` maps a key of the run settings,
//! `section.field` as the configuration file spells it (`"map_elites.initial_population"
//! = [20, 100, 500]`), to the values the sweep makes runs of. A run's value of each
//! factor is part of its identity, seed and folder name, spelled once by [`spell`]; its
//! settings are the sweep's with those values put in ([`settings_of`]), validated as any
//! configuration is, before anything runs.

use std::collections::BTreeMap;

use super::{ConfigError, RunSettings};

/// The setting factors of a sweep: key → the values listed, in their order.
pub type SettingFactors = BTreeMap<String, Vec<toml::Value>>;

/// One run's values of the setting factors: key → the value as [`spell`] writes it.
pub type FactorValues = BTreeMap<String, String>;

/// The text that names a value in identities, folder names and `summary.csv`: numbers in
/// their shortest form that reads back (`0.5`, `20`), strings bare, arrays as `[-2,2]`.
/// Only characters a folder name can hold are accepted.
pub(crate) fn spell(value: &toml::Value) -> Result<String, String> {
    let text = match value {
        toml::Value::Integer(i) => i.to_string(),
        toml::Value::Float(f) if f.is_finite() => f.to_string(),
        toml::Value::Float(f) => return Err(format!("{f} is not a finite number")),
        toml::Value::Boolean(b) => b.to_string(),
        toml::Value::String(s) => s.clone(),
        toml::Value::Array(items) => {
            let items: Vec<String> = items.iter().map(spell).collect::<Result<_, _>>()?;
            format!("[{}]", items.join(","))
        }
        toml::Value::Datetime(_) | toml::Value::Table(_) => {
            return Err("a date or a table cannot be a factor's value".into());
        }
    };
    let safe = |c: char| c.is_ascii_alphanumeric() || "._+-[],".contains(c);
    if text.is_empty() || !text.chars().all(safe) {
        return Err(format!(
            "`{text}` cannot name a run folder (letters, digits and . _ + - [ ] , only)"
        ));
    }
    Ok(text)
}

/// `base` with the setting `key` (`section.field`) set to `value`, validated.
pub(crate) fn apply(
    base: &RunSettings,
    key: &str,
    value: &toml::Value,
) -> Result<RunSettings, ConfigError> {
    let bad = |why: String| ConfigError::Invalid(format!("sweep.factors: \"{key}\" {why}"));
    let mut table = toml::Value::try_from(base).map_err(|e| bad(format!("cannot be set: {e}")))?;
    if let Some(t) = table.as_table_mut() {
        // The controller's section, left out at its defaults, is still there to be set.
        if !t.contains_key("controller") {
            let defaults = toml::Value::try_from(crate::controller::ControllerSettings::default())
                .map_err(|e| bad(format!("cannot be set: {e}")))?;
            t.insert("controller".into(), defaults);
        }
    }
    let sections: Vec<String> = table
        .as_table()
        .map(|t| t.keys().cloned().collect())
        .unwrap_or_default();
    let Some((section, field)) = key.split_once('.') else {
        return Err(bad(format!(
            "is not a run setting: write `section.field`, a section being one of {}",
            sections.join(", ")
        )));
    };
    let Some(fields) = table.get_mut(section).and_then(toml::Value::as_table_mut) else {
        return Err(bad(format!(
            "is not a run setting: `{section}` is not one of {}",
            sections.join(", ")
        )));
    };
    if section == "map_elites" && super::MapElitesSettings::OMITTED_WHEN_DEFAULT.contains(&field) {
        fields.entry(field).or_insert_with(|| value.clone());
    }
    let Some(slot) = fields.get_mut(field) else {
        let names: Vec<&String> = fields.keys().collect();
        return Err(bad(format!(
            "is not a run setting: {section} has no `{field}` (its settings: {})",
            names
                .iter()
                .map(|n| n.as_str())
                .collect::<Vec<_>>()
                .join(", ")
        )));
    };
    *slot = value.clone();
    let settings: RunSettings = table.try_into().map_err(|e: toml::de::Error| {
        bad(format!(
            "= {value}: {}",
            e.message()
                .lines()
                .next()
                .unwrap_or("not a value of this setting")
        ))
    })?;
    settings
        .validate()
        .map_err(|e| bad(format!("= {value}: {e}")))?;
    Ok(settings)
}

/// Every listed value of every factor spells, fits its setting and validates; no value
/// twice, no factor without values.
pub(crate) fn check(base: &RunSettings, factors: &SettingFactors) -> Result<(), ConfigError> {
    for (key, values) in factors {
        if values.is_empty() {
            return Err(ConfigError::Invalid(format!(
                "sweep.factors: \"{key}\" lists no values: the sweep would make no runs"
            )));
        }
        let mut seen = std::collections::BTreeSet::new();
        for value in values {
            let spelled = spell(value).map_err(|why| {
                ConfigError::Invalid(format!("sweep.factors: \"{key}\" = {value}: {why}"))
            })?;
            if !seen.insert(spelled.clone()) {
                return Err(ConfigError::Duplicate {
                    list: "factors",
                    value: format!("\"{key}\" = {spelled}"),
                });
            }
            apply(base, key, value)?;
        }
    }
    Ok(())
}

/// Every combination of the factors' values, the first key's varying slowest, each key's
/// values in their listed order; one empty combination when there are no factors.
pub(crate) fn combinations(factors: &SettingFactors) -> Vec<FactorValues> {
    let mut all = vec![FactorValues::new()];
    for (key, values) in factors {
        all = all
            .into_iter()
            .flat_map(|done| {
                values.iter().map(move |v| {
                    let mut next = done.clone();
                    next.insert(key.clone(), spell(v).expect("checked by `check`"));
                    next
                })
            })
            .collect();
    }
    all
}

/// The run settings of a run with the factor values `values`: `base` with each value put
/// in. The values are the spellings of listed values (checked by [`check`]).
pub(crate) fn settings_of(
    base: &RunSettings,
    factors: &SettingFactors,
    values: &FactorValues,
) -> RunSettings {
    let mut settings = base.clone();
    for (key, spelled) in values {
        let value = factors[key]
            .iter()
            .find(|v| spell(v).as_deref() == Ok(spelled.as_str()))
            .expect("a run's factor values are listed values");
        settings = apply(&settings, key, value).expect("checked by `check`");
    }
    settings
}

#[cfg(test)]
mod tests {
    use super::*;

    fn factors(text: &str) -> SettingFactors {
        toml::from_str(text).unwrap()
    }

    #[test]
    fn values_spell_in_their_shortest_form() {
        let f = factors("a = [20, 0.5, 2.0, \"literal\", true, [-2.0, 2.5]]");
        let spelled: Vec<String> = f["a"].iter().map(|v| spell(v).unwrap()).collect();
        assert_eq!(spelled, ["20", "0.5", "2", "literal", "true", "[-2,2.5]"]);
        assert!(spell(&toml::Value::String("a/b".into())).is_err());
        assert!(spell(&toml::Value::String(String::new())).is_err());
    }

    #[test]
    fn a_value_goes_into_its_setting_and_is_validated() {
        let base = RunSettings::default();
        let s = apply(
            &base,
            "map_elites.initial_population",
            &toml::Value::Integer(20),
        )
        .unwrap();
        assert_eq!(s.map_elites.initial_population, 20);
        assert_eq!(
            RunSettings {
                map_elites: base.map_elites.clone(),
                ..s.clone()
            },
            base
        );
        let s = apply(
            &base,
            "map_elites.turn_rate_extent",
            &factors("v = [[-2, 2]]")["v"][0],
        )
        .unwrap();
        assert_eq!(s.map_elites.turn_rate_extent, [-2.0, 2.0]);
        let s = apply(
            &base,
            "behaviour.turn_rate_reading",
            &toml::Value::String("literal".into()),
        )
        .unwrap();
        assert_ne!(s.behaviour, base.behaviour);
    }

    /// The variation, the selection and σ₂ are left out of the serialised settings at
    /// their defaults (earlier runs keep their seals) yet are settings a factor can set.
    #[test]
    fn settings_omitted_at_their_defaults_can_still_be_factors() {
        let base = RunSettings::default();
        let text = toml::to_string(&base).unwrap();
        for field in crate::config::MapElitesSettings::OMITTED_WHEN_DEFAULT {
            assert!(!text.contains(field), "{field} serialised at its default");
        }
        let s = apply(
            &base,
            "map_elites.variation",
            &toml::Value::String("iso-line-dd".into()),
        )
        .unwrap();
        assert_eq!(s.map_elites.variation, "iso-line-dd");
        assert!(
            toml::to_string(&s)
                .unwrap()
                .contains("variation = \"iso-line-dd\"")
        );
        let s = apply(
            &base,
            "map_elites.selection",
            &toml::Value::String("curiosity".into()),
        )
        .unwrap();
        assert_eq!(s.map_elites.selection, "curiosity");
        let s = apply(&base, "map_elites.line_sigma", &toml::Value::Float(0.5)).unwrap();
        assert_eq!(s.map_elites.line_sigma, 0.5);
        assert!(toml::to_string(&s).unwrap().contains("line_sigma = 0.5"));
        // Read back, the omitted fields are their defaults again.
        let back: RunSettings = toml::from_str(&text).unwrap();
        assert_eq!(back, base);
        for (key, value, want) in [
            (
                "map_elites.variation",
                "levy",
                "known: gaussian, iso-line-dd, cauchy",
            ),
            (
                "map_elites.selection",
                "novelty",
                "known: uniform, curiosity",
            ),
        ] {
            let e = apply(&base, key, &toml::Value::String(value.into()))
                .unwrap_err()
                .to_string();
            assert!(e.contains(want) && e.contains(value), "{e}");
        }
    }

    /// The two readings the paper leaves open: left out of the settings at their
    /// defaults (a default run's settings are byte for byte what they were before they
    /// existed), written when set, and factors like any setting.
    #[test]
    fn the_open_readings_are_omitted_at_their_defaults_and_can_be_factors() {
        use crate::controller::PhaseUnit;
        use crate::mutation::SomeK;
        let base = RunSettings::default();
        let text = toml::to_string(&base).unwrap();
        assert!(
            !text.contains("controller") && !text.contains("phase_unit"),
            "{text}"
        );
        assert!(!text.contains("some_k"), "{text}");
        let json = serde_json::to_string(&base).unwrap();
        assert!(
            !json.contains("controller") && !json.contains("some_k"),
            "{json}"
        );
        let s = apply(
            &base,
            "controller.phase_unit",
            &toml::Value::String("radian".into()),
        )
        .unwrap();
        assert_eq!(s.controller.phase_unit, PhaseUnit::Radian);
        assert_eq!(
            RunSettings {
                controller: base.controller,
                ..s.clone()
            },
            base
        );
        let written = toml::to_string(&s).unwrap();
        assert!(written.contains("[controller]") && written.contains("phase_unit = \"radian\""));
        assert_eq!(toml::from_str::<RunSettings>(&written).unwrap(), s);
        let s = apply(&base, "map_elites.some_k", &toml::Value::Integer(4)).unwrap();
        assert_eq!(s.map_elites.some_k, SomeK::Fixed(4));
        assert!(toml::to_string(&s).unwrap().contains("some_k = 4"));
        let s = apply(
            &base,
            "map_elites.some_k",
            &toml::Value::String("genes".into()),
        )
        .unwrap();
        assert_eq!(s, base);
        // Bad values name the key, on one line.
        for (key, value) in [
            ("map_elites.some_k", toml::Value::Integer(0)),
            ("map_elites.some_k", toml::Value::Integer(-1)),
            ("map_elites.some_k", toml::Value::Integer(10_001)),
            ("map_elites.some_k", toml::Value::Float(2.5)),
            ("map_elites.some_k", toml::Value::String("all".into())),
            ("map_elites.some_k", toml::Value::Boolean(true)),
            (
                "controller.phase_unit",
                toml::Value::String("degree".into()),
            ),
            ("controller.phase_unit", toml::Value::Integer(1)),
        ] {
            let e = apply(&base, key, &value).unwrap_err().to_string();
            assert!(e.contains(key) && !e.contains('\n'), "{key} = {value}: {e}");
        }
        let e = apply(&base, "controller.unit", &toml::Value::Integer(1))
            .unwrap_err()
            .to_string();
        assert!(e.contains("its settings: phase_unit"), "{e}");
    }

    #[test]
    fn bad_keys_and_values_are_named_on_one_line() {
        let base = RunSettings::default();
        let int = toml::Value::Integer(0);
        for (key, value, want) in [
            (
                "map_elites.initial_populaton",
                &int,
                "has no `initial_populaton`",
            ),
            (
                "mapelites.initial_population",
                &int,
                "`mapelites` is not one of",
            ),
            ("sigma", &int, "write `section.field`"),
            ("map_elites.initial_population", &int, "at least 1"),
            (
                "map_elites.initial_population",
                &toml::Value::String("many".into()),
                "\"map_elites.initial_population\" = \"many\"",
            ),
            (
                "evaluation.tilt_limit_deg",
                &toml::Value::Float(120.0),
                "tilt_limit_deg must be in (0, 90]",
            ),
        ] {
            let e = apply(&base, key, value).unwrap_err().to_string();
            assert!(e.contains(want), "{key}: {e}");
            assert!(!e.contains('\n'), "{e}");
        }
        let twice = factors("\"map_elites.initial_population\" = [20, 20]");
        assert!(
            check(&base, &twice)
                .unwrap_err()
                .to_string()
                .contains("twice")
        );
        let none = factors("\"map_elites.initial_population\" = []");
        assert!(
            check(&base, &none)
                .unwrap_err()
                .to_string()
                .contains("no values")
        );
    }

    #[test]
    fn combinations_cover_every_pair_in_key_order() {
        let f = factors(
            "\"map_elites.initial_population\" = [20, 100]\n\
             \"evaluation.tilt_limit_deg\" = [30.0, 60.0, 90.0]",
        );
        let all = combinations(&f);
        assert_eq!(all.len(), 6);
        assert_eq!(all[0]["evaluation.tilt_limit_deg"], "30");
        assert_eq!(all[0]["map_elites.initial_population"], "20");
        assert_eq!(all[1]["map_elites.initial_population"], "100");
        assert_eq!(
            combinations(&SettingFactors::new()),
            vec![FactorValues::new()]
        );
        let s = settings_of(&RunSettings::default(), &f, &all[5]);
        assert_eq!(s.map_elites.initial_population, 100);
        assert!((s.evaluation.tilt_limit_deg - 90.0).abs() < 1e-12);
    }
}
