"""The ship's motion: response-amplitude-operator tables (`rao.py`) and the prescribed
motion they give in a sea of regular components, with forward speed (`motion.py`)."""
