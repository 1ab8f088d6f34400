from setuptools import setup

setup(name='turtle_tf2_py', packages=['turtle_tf2_py'], entry_points={'console_scripts': [
    'turtle_tf2_broadcaster = turtle_tf2_py.turtle_tf2_broadcaster:main',
    'turtle_tf2_listener = turtle_tf2_py.turtle_tf2_listener:main',
    'circler = turtle_tf2_py.circler:main',
]})
