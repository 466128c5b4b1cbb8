"""The simulated station: MultibodyPlant + SceneGraph with hydroelastic contact, the sensor chain, ground truth."""
