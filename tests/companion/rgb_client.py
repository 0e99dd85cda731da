#!/usr/bin/env python3
"""Asks for every RGB frame with its labels, hovers, and reports what it saw."""
import os, sys
sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "python"))
import numpy as np
from adit_client import Client, position, rgb_image, label_image

with Client(name="rgb client", rate_hz=50, rgb_every_nth=1) as c:
    obs = c.reset()
    frames, classes, bright, person_px, n = 0, set(), 0.0, 0, 0
    home = [c.config.home_W.x, c.config.home_W.y, c.config.home_W.z + 1.2]
    while obs is not None:
        n += 1
        for f in obs.rgb:
            img, lab = rgb_image(f), label_image(f)
            assert img.shape == (c.config.rgb.height, c.config.rgb.width, 3)
            frames += 1
            bright = float(img.mean())
            if lab is not None:
                classes.update(np.unique(lab[:, :, 0]).tolist())
                person_px = max(person_px, int((lab[:, :, 2] > 0).sum()))
        c.record("rgb_frames", frames)
        c.record("mean_brightness", bright)
        c.record("label_classes", len(classes))
        c.record("max_instance_pixels", person_px)
        obs = c.step(position(home), command="arm" if n == 1 else None, finished=n > 250)
