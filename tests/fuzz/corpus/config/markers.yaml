%YAML:1.0
# Floor markers: position on the floor plane in W [m].
markers:
  - id: 1
    x: -1.0
    z: -0.5
  - id: 2
    x: 0.0
    z: 0.0
  - id: 3
    x: 0.0
    z: -2.0
# Known objects: position in W [m].
objects:
  - name: "box_corner"
    position: [0.0, -1.45, 1.0]
