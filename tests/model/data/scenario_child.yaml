name: test_child
base: scenario_base.yaml
run: {contact: exact}
overrides:
  "model.couplings.drag_od.coefficient_nms_rad": 6.0e-3
  "engine.harmonics[0].amplitude_nm": 40.0
  "model.bodies.unloaded_od.inertia_kg_m2": 3.0e-4
