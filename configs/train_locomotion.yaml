# defaults live in train_locomotion.py Config; override here
