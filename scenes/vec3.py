"""3-vector helpers on tuples for the scene generator scripts (cornell/, two_rooms/)."""


def sub(a, b): return tuple(x - y for x, y in zip(a, b))
def cross(a, b): return (a[1]*b[2]-a[2]*b[1], a[2]*b[0]-a[0]*b[2], a[0]*b[1]-a[1]*b[0])
def dot(a, b): return sum(x * y for x, y in zip(a, b))
def normalize(a):
    l = dot(a, a) ** 0.5
    return tuple(x / l for x in a)
