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
    observed_neighbours: true     # a voxel turns free only once its 26 neighbours were observed
    blocked_keeps_occupied: true  # a scan with a point beside a voxel (none in it) keeps its occupied streak
    fov_min: -7.0       # deg, the sensor's vertical field of view (sensor frame)
    fov_max: 52.0
    edge_guard: 3.0     # deg: rays this close to the field of view's edges ...
    edge_margin: 11.0   # m: ... stop marking free space this far short of their point (11: none)
    pose_jump: 0.25     # m beyond the constant-velocity prediction: an odometry jump (0: never)
    pose_jump_yaw: 0.0  # deg, the same for the heading (0: not checked; detector/motion_segmenter.hpp says why)
    pose_jump_reanchor: true  # the grid moves with a jump (false: it starts afresh, blind for tau_u)
  cluster:
    voxel: 0.2          # m, 26-neighbour connectivity
    min_points: 20      # the fitted floor (detector/README.md); storm-ng-sensitive.yaml: 3
    min_density: 30     # points per m^3 of the cluster's box
    nn_radius: 0.2      # m
    max_touching: 0.6   # share of points within nn_radius of a static point
    nn_check: true
    nn_subtract: false  # true: touching points leave the cluster instead of the cluster going (measured, not shipped)
  tracker:
    gate: 0.75          # m, Algorithm 1's distance tolerance
    confirm_hits: 3
    max_coast: 0.5      # s
    max_2d_only: 1.0    # s a track may live on 2D cells alone (storm)
    min_speed_2d: 0.3   # m/s: slower tracks are not recovered by 2D cells (storm)
    explained_2d: false # true: a 2D cell near a 3D detection recovers nothing (storm)
    explain_radius: 0   # m, how near (0: the gate; storm: 0.55)
    report_coasting: false  # true: confirmed tracks reported at their prediction while they coast (measured, not shipped)
    sigma_meas: 0.08    # m
    sigma_accel: 4.0    # m/s^2
    sigma_turn: 2.0     # rad/s
    sigma_climb: 1.0    # rad/s
  grow: true            # grow dynamic points one voxel before clustering
dynablox:              # its own sections, Dynablox's names and defaults (detector/dynablox/config.hpp)
  tsdf:
    voxel_size: 0.2             # m (the paper's grid)
    voxels_per_side: 16         # per voxblox block
    truncation_distance: 0.4    # m
    max_weight: 1000
    min_ray_length: 0.5         # m
    max_ray_length: 20.0        # m
    use_weight_dropoff: true
    horizontal_resolution: 180  # range image of the Mid-360: 2 deg per pixel
    vertical_resolution: 53
    vertical_fov: 104           # deg, +-52
  ever_free:
    counter_to_reset: 150       # frames occupied before ever-free is taken back
    temporal_buffer: 2          # frames of gap in an occupied streak
    burn_in_period: 5           # frames unoccupied (with the neighbourhood) before ever-free
    tsdf_occupancy_threshold: 0.3  # m
    neighbor_connectivity: 26
  clustering:
    min_cluster_size: 20        # points
    max_cluster_size: 200000
    min_extent: 0.0             # m, the voxel box's diagonal
    max_extent: 200000.0
    grow_clusters_twice: false
    min_cluster_separation: 0.2 # m
    check_cluster_separation_exact: false
    neighbor_connectivity: 6
  tracking:
    min_track_duration: 0       # frames
    max_tracking_distance: 1.0  # m
lvdot-nc:              # lvdot and lvdot-lidar read the same section: the original LV-DOT's own keys
  lvdot:               # (cfg/detector_param.yaml at 449bf2c; defaults shown; detector/lvdot/config.hpp)
    time_step: 0.033                  # s, its four timers' period (3 ticks per 10 Hz scan)
    body_to_lidar: [1, 0, 0, 0,  0, 1, 0, 0,  0, 0, 1, 0.15,  0, 0, 0, 1]
    depth_scale_factor: 1000          # depth units per metre
    depth_min_value: 0.5              # m
    depth_max_value: 5.0              # m
    depth_filter_margin: 10           # px
    depth_skip_pixel: 2               # px
    ground_height: 0.2                # m, world
    roof_height: 2.0                  # m, world
    voxel_occupied_thresh: 5          # depth points per 0.1 m voxel
    dbscan_min_points_cluster: 20     # depth DBSCAN
    dbscan_search_range_epsilon: 0.05 # m^2: a squared distance, as the original compares it
    lidar_DBSCAN_min_points: 10
    lidar_DBSCAN_epsilon: 0.05        # m^2 (0.224 m)
    downsample_threshold: 3500        # points above which the voxel grid runs
    gaussian_downsample_rate: 6       # m, sigma of the random thinning (an integer)
    filtering_BBox_IOU_threshold: 0.2
    max_match_range: 0.5              # m
    max_size_diff_range: 0.5          # m
    feature_weight: [3.0, 3.0, 0.1, 0.5, 0.5, 0.05, 0, 0, 0]
    history_size: 100
    fix_size_history_threshold: 10
    fix_size_dimension_threshold: 0.4
    kalman_filter_param: [0.25, 0.01, 0.05, 0.05, 0.04, 0.3, 0.6]
    kalman_filter_averaging_frames: 10
    frame_skip: 5
    dynamic_velocity_threshold: 0.2   # m/s
    dynamic_voting_threshold: 0.8
    frames_force_dynamic: 10
    frames_force_dynamic_check_range: 30
    dynamic_consistency_threshold: 15
    target_constrain_size: true
    target_object_size: [0.5, 0.5, 1.5]
    max_object_size: [3.0, 3.0, 2.0]
    random_seed: 1                    # ours: the thinning's generator (1: an unseeded rand())
    ticks: 0                          # ours: timer ticks per scan (0: from the stamps)
    visualisation_reseeds_rand: false # ours: true gives the ROS node's rand() (RViz reseeds it)
storm:                 # STORM NG's sections (mos, cluster, tracker, grow) plus GridNet's
  gridnet:
    model: models/gridnet.pt   # relative: from the working folder, then the source tree
    threshold: 0.5             # dynamic probability of a cell
    min_cells: 2               # cells of a component to make a 2D detection
    peak_radius: 0.5           # m: components split at probability peaks this far apart (0: never)
    threads: 1                 # LibTorch threads of the GridNet thread
    cpu: -1                    # the core of the GridNet thread (-1: any; pinned, it stops sharing a core with the OGM pipeline)
    floor: 0.0                 # m: the world z of the floor (a sensor 0.5 m up at the world origin: -0.5)
    z_min: 0.1                 # m above the floor: the lowest point GridNet takes (-0.5: the floor's too)
  tracker:
    explained_2d: true         # storm's default: a 2D cell near a 3D detection recovers nothing
    explain_radius: 0.55       # m: near means within this (0: the gate)
