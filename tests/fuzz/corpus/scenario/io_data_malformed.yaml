# Malformed YAML on line 5: a second ':' in a plain value.
name: malformed
leader: {pose: [0, 0, 0], v: 1, omega: 0}
robots:
  - id: 1: 2
