"""Pilots for GraspEnv's operator seat (docs/python.md): a baseline and a template to start from."""
import numpy as np


class ScriptedPilot:
    """Clears the table in env.order: above the object (0.14 m), down to it, close (0.6 s), lift
    0.2 m, over the bin, down to 0.1 m above its rim, open (0.4 s); the velocity proportional to the
    distance to the phase's goal (gain k, 1/s), at least 0.02 m/s and at most the gamepad's v_max.
    pilot(obs) -> the action [v_x, v_y, v_z, grip]. It sees the scene as it is (no noise, no reaction
    time), unlike the simulated operator (docs/grasping.md)."""

    def __init__(self, env, k=4.0):
        self.i = {n: j for j, n in enumerate(env.observation_names)}
        self.order, self.n = list(env.order), 0
        self.v_max, self.k, self.dt = env.action_space.high[0], k, env.dt
        self.phase, self.wait, self.lift = "approach", 0.0, None

    def _get(self, obs, name):
        return np.array([obs[self.i[f"{name}_{a}"]] for a in "xyz"])

    def __call__(self, obs):
        phi = self._get(obs, "phi")
        if self.n >= len(self.order):
            return np.zeros(4)
        obj = self._get(obs, f"obj{self.order[self.n]}")
        bin_c = np.array([obs[self.i["bin_x"]], obs[self.i["bin_y"]], obs[self.i["bin_rim_z"]] + 0.1])
        grip = self.phase in ("close", "lift", "carry")
        goal, tol = phi, 0.01
        if self.phase == "approach":
            goal = obj + [0, 0, 0.14]
        elif self.phase == "descend":
            goal, tol = obj + [0, 0, 0.006], 0.004
        elif self.phase in ("close", "release"):
            self.wait += self.dt
            if self.wait >= (0.6 if self.phase == "close" else 0.4):
                self.wait = 0.0
                if self.phase == "close":
                    self.phase, self.lift = "lift", phi + [0, 0, 0.2]
                else:
                    self.phase, self.n = "approach", self.n + 1
            return np.array([0, 0, 0, 1.0 if grip else 0.0])
        elif self.phase == "lift":
            goal = self.lift
        elif self.phase == "carry":
            goal = np.array([bin_c[0], bin_c[1], self.lift[2]])
        elif self.phase == "lower":
            goal, grip = bin_c, True
        d = goal - phi
        dist = np.linalg.norm(d)
        if dist < tol:
            self.phase = {"approach": "descend", "descend": "close", "lift": "carry", "carry": "lower",
                          "lower": "release"}[self.phase]
            return np.array([0, 0, 0, 1.0 if grip or self.phase == "close" else 0.0])
        v = d / dist * min(max(self.k * dist, 0.02), self.v_max)
        return np.append(v, 1.0 if grip else 0.0)
