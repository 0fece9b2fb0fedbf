# Any single-actuator MJCF the suite has never seen (docs/own_plant.md)
name: mjcf
mjcf: ???
actuator: ???
sensor: auto
relative_degree: 2
