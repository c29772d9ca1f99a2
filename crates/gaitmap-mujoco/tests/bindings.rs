//! The checked-in FFI bindings against bindgen's output on the headers of this build
//! (only with the feature `regenerate-bindings`, which makes them afresh; run by
//! `scripts/check-bindings` for both engines).

#[cfg(feature = "regenerate-bindings")]
#[test]
fn the_checked_in_bindings_are_what_bindgen_makes_of_these_headers() {
    let fresh = std::fs::read_to_string(env!("GAITMAP_BINDINGS")).unwrap();
    let checked_in = std::fs::read_to_string(env!("GAITMAP_CHECKED_IN_BINDINGS"))
        .unwrap_or_else(|e| panic!("{}: {e}", env!("GAITMAP_CHECKED_IN_BINDINGS")));
    if fresh != checked_in {
        let line = fresh
            .lines()
            .zip(checked_in.lines())
            .position(|(a, b)| a != b)
            .map_or(fresh.lines().count().min(checked_in.lines().count()), |i| i)
            + 1;
        panic!(
            "{} differs from bindgen's output at line {line}: run scripts/regenerate-bindings \
             (and commit the file) if the change is meant",
            env!("GAITMAP_CHECKED_IN_BINDINGS")
        );
    }
}

#[cfg(feature = "regenerate-bindings")]
#[test]
fn the_bindings_are_the_fresh_ones_under_this_feature() {
    assert_ne!(
        env!("GAITMAP_BINDINGS"),
        env!("GAITMAP_CHECKED_IN_BINDINGS")
    );
}

#[cfg(not(feature = "regenerate-bindings"))]
#[test]
fn without_the_feature_the_build_uses_the_checked_in_bindings() {
    assert_eq!(
        env!("GAITMAP_BINDINGS"),
        env!("GAITMAP_CHECKED_IN_BINDINGS")
    );
}
