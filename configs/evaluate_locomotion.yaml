# defaults live in evaluate.py LocomotionConfig; override here
