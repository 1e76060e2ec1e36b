# auf default scenario: a department building like the AuF paper's.
# Every value here can be overridden in a scenario file passed to `auf run`.
name: department
seed: 1
floors:
  - name: 3F              # long corridors lined with offices, as the paper's 3rd floor
    layout: corridors
    width_m: 70
    height_m: 90
    resolution_m: 0.05
    access_points: 16
  - name: 6F              # offices around a large open square, as the paper's 6th floor
    layout: square
    width_m: 70
    height_m: 90
    resolution_m: 0.05
    access_points: 14
