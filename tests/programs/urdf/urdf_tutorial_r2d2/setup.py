from setuptools import setup

setup(name='urdf_tutorial_r2d2',
      entry_points={'console_scripts': ['state_publisher = urdf_tutorial_r2d2.state_publisher:main']})
