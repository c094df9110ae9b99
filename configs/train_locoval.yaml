# defaults live in train_locoval.py Config; override here
