# defaults live in filter_poses.py Config; override here
