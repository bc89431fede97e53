"""Small FabHaL programs several tests use."""

# a 29 mm double hook asked to span the bird-feeder beam's two hooks, 630 mm apart: a loop that cannot close
BRIDGE = """a = Assembly()
env = Environment({"feeder": BirdFeederEnv()})
a.start_with(env, Frame([0, 0, 0], [0, 0, 0]))
d1 = DoubleHook()
a.connect(d1.hook1, env.hook1)
a.connect(d1.hook2, env.hook2)
"""
