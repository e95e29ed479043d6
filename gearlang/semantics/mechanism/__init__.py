"""The mechanism's statements: bodies and gears, helix hands, meshes and worms, and the drafts a train collects before they become the model."""
