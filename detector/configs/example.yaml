# Detector configuration overrides for `storm demo --detector-config FILE`: one section per
# detector name; any key left out keeps that detector's default (shown here for storm-ng).
storm-ng:
  mos:
    tau_u: 1.0          # s unoccupied (no occupied neighbour) before a voxel is free space
    tau_o: 0.5          # s occupied before a free voxel stops being free
    free_margin: 0.3    # m before each point where its ray stops marking free space
    min_range: 0.3      # m
    max_range: 11.0     # m
    resolution: 0.2     # m voxel
    radius: 11.0        # m, the grid's horizontal half extent
    z_min: -1.0         # m, world z range of the grid
    z_max: 4.0
    static_spreads: false
  cluster:
    voxel: 0.2          # m, 26-neighbour connectivity
    min_points: 3
    min_density: 30     # points per m^3 of the cluster's box
    nn_radius: 0.2      # m
    max_touching: 0.6   # share of points within nn_radius of a static point
    nn_check: true
  tracker:
    gate: 0.75          # m, Algorithm 1's distance tolerance
    confirm_hits: 3
    max_coast: 0.5      # s
    sigma_meas: 0.08    # m
    sigma_accel: 4.0    # m/s^2
    sigma_turn: 2.0     # rad/s
    sigma_climb: 1.0    # rad/s
  grow: true            # grow dynamic points one voxel before clustering
dynablox:
  cluster: {min_points: 20}
