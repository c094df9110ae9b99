# defaults live in evaluate.py MetricsConfig; override here
