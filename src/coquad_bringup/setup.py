from glob import glob

from setuptools import find_packages, setup

PACKAGE = "coquad_bringup"

setup(
    name=PACKAGE,
    version="0.1.0",
    packages=find_packages(exclude=["test"]),
    data_files=[
        ("share/ament_index/resource_index/packages", ["resource/" + PACKAGE]),
        ("share/" + PACKAGE, ["package.xml"]),
        ("share/" + PACKAGE + "/config", ["config/coquad.yaml", "config/fastdds.xml"]),
        ("share/" + PACKAGE + "/config/vehicles", sorted(glob("config/vehicles/*.yaml"))),
        ("share/" + PACKAGE + "/config/profiles", sorted(glob("config/profiles/*.yaml"))),
    ],
    install_requires=["setuptools"],
    zip_safe=True,
    maintainer="coquad maintainers",
    maintainer_email="maintainers@coquad.org",
    description="Brings the coquad graph up: the launcher and its parameters file.",
    license="Apache-2.0",
    entry_points={"console_scripts": ["coquad_launch = coquad_bringup.launch:main"]},
)
