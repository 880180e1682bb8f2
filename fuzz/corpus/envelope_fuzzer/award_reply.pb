r

robotsample1(ˆ0ˆ