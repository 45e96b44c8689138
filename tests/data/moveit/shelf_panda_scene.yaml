robot_model_name: panda
world:
  collision_objects:
    - id: board0
      primitives:
        - type: box
          dimensions: [0.35, 0.9, 0.025]
      primitive_poses:
        - position: [0.75, 0.0, 0.25]
          orientation: [0, 0, 0, 1]
    - id: board1
      primitives:
        - type: box
          dimensions: [0.35, 0.9, 0.025]
      primitive_poses:
        - position: [0.75, 0.0, 0.6]
          orientation: [0, 0, 0, 1]
    - id: board2
      primitives:
        - type: box
          dimensions: [0.35, 0.9, 0.025]
      primitive_poses:
        - position: [0.75, 0.0, 0.95]
          orientation: [0, 0, 0, 1]
    - id: left
      primitives:
        - type: box
          dimensions: [0.35, 0.025, 1.0]
      primitive_poses:
        - position: [0.75, -0.45, 0.6]
          orientation: [0, 0, 0, 1]
    - id: right
      primitives:
        - type: box
          dimensions: [0.35, 0.025, 1.0]
      primitive_poses:
        - position: [0.75, 0.45, 0.6]
          orientation: [0, 0, 0, 1]
    - id: back
      primitives:
        - type: box
          dimensions: [0.025, 0.9, 1.0]
      primitive_poses:
        - position: [0.93, 0.0, 0.6]
          orientation: [0, 0, 0, 1]
name: "shelf"
fixed_frame_transforms:
  - transform:
      translation: [0, 0, 0]
      rotation: [0, 0, 0, 1]
    child_frame_id: world
