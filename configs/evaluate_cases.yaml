# defaults live in evaluate.py CasesConfig; override here
