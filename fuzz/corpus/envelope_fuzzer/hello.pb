
robotsecret