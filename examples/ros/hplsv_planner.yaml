# Parameters of the ROS 2 node (`hplsv ros --params-file examples/ros/hplsv_planner.yaml`),
# Nav2's layout: the node's own settings, then plan parameters under the HTTP API's names
# (docs/ros.md lists them; every one left out has its documented default).
hplsv_planner:
  ros__parameters:
    planner: hplsv               # a goal's empty planner_id: astar, proxemic, oracle or hplsv
    global_frame: map
    robot_base_frame: base_link  # its pose in global_frame (TF) starts goals with use_start false
    map_topic: /map
    people_topic: /people        # people_msgs/People; "" to leave it out
    people_poses_topic: ""       # geometry_msgs/PoseArray of standing people; "" to leave it out
    people_timeout_s: 2.0
    publish_costmap: true        # social_costmap (OccupancyGrid) and social_costmap_raw (nav2_msgs/Costmap)
    service_mapping: enhanced    # the robot's RMW: enhanced (Fast DDS, the default) or cyclone
    use_sim_time: false
    # plan parameters, as in POST /v1/plan's params
    robot_radius: 0.22
    inflation_radius: 0.55
    cost_scaling_factor: 3.0
    goal_tolerance: 0.25
