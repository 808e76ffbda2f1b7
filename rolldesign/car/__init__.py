"""The car's inputs: reading and writing car files (`files`, `carfile`, `toml_files`), the plausibility of
what was written (`plausibility`), tyre property files and their coefficients (`tir`, `mf_coefficients`,
`tyre_input`), payload and load cases (`payload`, `loadcase`) and the suspension hardware layer
(`suspension/`). Each is one layer between the files and the model: it returns the `Vehicle` and
`Design` (rolldesign.params) that the model takes. docs/architecture.md has the map.
"""
