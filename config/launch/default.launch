# The processes the main job starts, one per line: program (in build/bin) and its arguments.
# Paths are relative to the repository root. The tele-operation scenario replaces this list once it exists.
aerodb-service --config config/aerodb-service.yaml
flight-dynamics --config config/flight-dynamics.yaml
recorder --config config/recorder.yaml --output-dir runs/recordings
vehicle-sim --config config/vehicle-sim.yaml
