# One BODY_18 joint in the image.
float32 u            # [px] column, in the raw (distorted) image
float32 v            # [px] row
float32 confidence   # [0, 1]; negative coordinates or 0 mean not detected
