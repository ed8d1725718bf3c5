# A Drucker-Prager block (the aluminium bars of Bui et al. 2008) collapsing against a back wall,
# as a custom scene: bodies and walls given explicitly, with the initial K0 stress, the settling
# stage, the rest stop and the runout/height probe a template would add.
name: dp_block
spacing: 0.005
domain: {lower: [-0.05, -0.05], upper: [0.6, 0.3]}
material: {model: drucker_prager, set: bui2008_aluminium}
bodies:
  - box: {lower: [0.0, 0.0], upper: [0.2, 0.1]}
walls:
  - {name: base, normal: [0, 1], span: [[-0.02, 0.0], [0.58, 0.0]], condition: no_slip}
  - {name: back, normal: [1, 0], span: [[0.0, 0.0], [0.0, 0.2]], condition: coulomb, friction: 0.28}
  - {name: gate, normal: [-1, 0], span: [[0.2, 0.0], [0.2, 0.2]], condition: coulomb, friction: 0.28, removal_time: 0.0}
geostatic_stress: {}
probe: {flow_axis: x, reference_length: 0.2}
run:
  geostatic: {}
  t_end: 0.8
  output_interval: 0.02
  rest: {fraction: 1.0e-4, hold_time: 0.06}
