//! The FMI unit: FMI 2.0 (Model Exchange and Co-Simulation) and FMI 3.0 C ABI, kept thin over
//! a model core, plus the model-description writer and FMU packaging.
