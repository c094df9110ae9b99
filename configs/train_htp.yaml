# defaults live in train_htp.py Config; override here
