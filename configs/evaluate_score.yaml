# defaults live in evaluate.py ScoreConfig; override here
