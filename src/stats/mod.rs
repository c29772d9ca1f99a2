//! Statistics of SPEC §7: Cliff's delta, the Pareto delta, stratified bootstrap intervals
//! and the effect-size tables.
