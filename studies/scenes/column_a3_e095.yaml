# SIMSAND column (Yin et al. 2018): a = 3, e0 = 0.95, 2D plane strain, gate removed at once.
name: column_a3_e095
scene: column
spacing: 0.005
material: {model: simsand, set: toyoura, parameters: {initial_void_ratio: 0.95}}
column: {aspect_ratio: 3.0}
