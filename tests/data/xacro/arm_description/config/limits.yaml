# joint limits of the arm [rad]; velocity [rad/s]
joint1: {lower: -3.14159, upper: 3.14159}
joint2: {lower: !degrees -90, upper: !degrees 90}
joint3: {lower: -2.0, upper: 2.5}
velocity: 3.15
