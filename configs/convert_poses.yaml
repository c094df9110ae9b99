# defaults live in convert_poses.py Config; override here
