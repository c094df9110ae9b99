# defaults live in evaluate.py HTPConfig; override here
