# defaults live in evaluate.py TableConfig; override here
