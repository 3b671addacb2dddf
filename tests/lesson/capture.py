#!/usr/bin/env python3
"""Runs one of the lesson's own programs (unmodified, from tests/lesson/grafica/examples) and
reads its frames back: the frame after each step of a plan of key presses.

    python3 capture.py PROGRAM.py OUT_DIR PLAN.json

PLAN.json is a list of [name, [keys]]: before the frame saved as OUT_DIR/name.png, the keys
(GLFW key names without KEY_, e.g. "1", "Q", "SPACE", "LEFT_CONTROL") are pressed through the
program's own key callback, in order, one frame earlier. Frames are read from the back buffer
just before the program swaps it (8-bit RGB, row 0 at the top). The program runs in a window
of its own, so it needs an X display (xvfb-run) and an OpenGL 3.3 context (Mesa's llvmpipe).
Exits 0 only when every frame of the plan was saved; prints the GL renderer on stderr.
"""
import json
import os
import runpy
import sys

import glfw
import numpy as np
from OpenGL import GL
from PIL import Image


def main():
    program, out, plan_file = sys.argv[1:4]
    with open(plan_file) as f:
        plan = json.load(f)
    os.makedirs(out, exist_ok=True)
    state = {"callback": None, "index": 0, "wait": 1, "pressed": False}
    real_set_key_callback = glfw.set_key_callback
    real_swap = glfw.swap_buffers

    def set_key_callback(window, callback):
        state["callback"] = callback
        return real_set_key_callback(window, callback)

    def press(window, keys):
        for key in keys:
            state["callback"](window, getattr(glfw, "KEY_" + key), 0, glfw.PRESS, 0)

    def swap_buffers(window):
        if not state["pressed"]:
            # The first step's keys, before anything is saved.
            print("GL_RENDERER:", GL.glGetString(GL.GL_RENDERER).decode(), file=sys.stderr)
            press(window, plan[0][1])
            state["pressed"] = True
            state["wait"] = 1
            return real_swap(window)
        state["wait"] -= 1
        if state["wait"] < 0:
            name = plan[state["index"]][0]
            width, height = glfw.get_framebuffer_size(window)
            GL.glPixelStorei(GL.GL_PACK_ALIGNMENT, 1)
            GL.glReadBuffer(GL.GL_BACK)
            data = GL.glReadPixels(0, 0, width, height, GL.GL_RGB, GL.GL_UNSIGNED_BYTE)
            image = np.frombuffer(data, np.uint8).reshape(height, width, 3)[::-1]
            Image.fromarray(image).save(os.path.join(out, name + ".png"))
            state["index"] += 1
            if state["index"] == len(plan):
                glfw.set_window_should_close(window, True)
            else:
                press(window, plan[state["index"]][1])
                state["wait"] = 1
        return real_swap(window)

    glfw.set_key_callback = set_key_callback
    glfw.swap_buffers = swap_buffers
    sys.argv = [program]
    runpy.run_path(program, run_name="__main__")
    if state["index"] != len(plan):
        sys.exit(f"{program} ended after {state['index']} of {len(plan)} frames")


if __name__ == "__main__":
    main()
